#!/usr/bin/env bash
# Fresh Debian 12 machine -> installed dependencies, the inputs the configs need, a Release build of the
# deform executable, and the default job run end to end.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
bash scripts/install_deps.sh
bash data-gen/debian_data.sh
bash scripts/build.sh --target deform
job=configs/human-poisson.json
./build/deform validate "$job"
./build/deform run "$job"
echo "demo outputs: $(pwd)/out/human-poisson/ (OBJ frames and report.json); $((SECONDS - start)) s in all"
