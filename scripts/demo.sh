#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, a Release build, and the default job run end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
job=configs/human-poisson.json
./build/deform validate "$job"
./build/deform run "$job"
echo "demo outputs: $(pwd)/out/human-poisson/ (OBJ frames and report.json)"
