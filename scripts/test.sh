#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, a Release build, and the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --timeout 900 -j2
