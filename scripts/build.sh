#!/usr/bin/env bash
# Configure and build deform (Release) into build/. Extra arguments go to the build tool.
# The full log is build/build.log; on failure its tail is printed.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
log=build/build.log
# ccache (installed by install_deps.sh) makes a rebuild of an unchanged file a cache hit, also from
# another checkout: paths are hashed relative to the checkout and its folder name is not hashed.
cache=()
if command -v ccache > /dev/null; then
  cache=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${cache[@]}" > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build build -j"$(nproc)" "$@" >> "$log" 2>&1 || { tail -60 "$log"; exit 1; }
echo "built build/deform"
