#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, the inputs the configs need, a Release build of
# everything (library, executable, tests, benchmarks), and the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
bash scripts/install_deps.sh
bash data-gen/debian_data.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --timeout 900 -j2
echo "tests passed; $((SECONDS - start)) s in all"
