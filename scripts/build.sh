#!/usr/bin/env bash
# Configure and build deform (Release) into build/. Extra arguments go to the build tool.
# The full log is build/build.log; on failure its tail is printed.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
log=build/build.log
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build build -j"$(nproc)" "$@" >> "$log" 2>&1 || { tail -60 "$log"; exit 1; }
echo "built build/deform"
