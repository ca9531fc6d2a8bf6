#!/usr/bin/env bash
# Install the Debian 12 packages deform needs, only those missing. Run as root (or with sudo).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  ccache             # scripts/build.sh, scripts/hardening.sh: a rebuild (CI's second build, the sanitizer build) hits the cache
  libeigen3-dev libspectra-dev libcli11-dev nlohmann-json3-dev
  libopenmesh-dev libopenimageio-dev catch2
  openimageio-tools  # libopenimageio-dev's CMake config exports its tools as imported targets (/usr/bin/iconvert ...) but does not depend on them
  libcgal-dev        # planar: constrained Delaunay triangulation of the cage interior; ARAP baseline
  libcgal-demo       # test data: armadillo and broken meshes (holes, zero-area faces)
  python3-skimage    # test data: horse.png, logo.png, astronaut.png
  python3-jsonschema # tests: configs/*.json against configs/schema.json
  python3-numpy
  slurm-wlm munge    # tests/farm: a single-node Slurm cluster for scripts/farm/slurm-submit (docs/FARM.md)
  clang-14           # scripts/hardening.sh: libFuzzer targets (tests/fuzz) and the ASan+UBSan test build
  libclang-rt-14-dev # scripts/hardening.sh: clang's libFuzzer and sanitizer runtimes
  libassimp-dev      # lib/rig (required): rig files (FBX, glTF 2.0, COLLADA, .x, ...) read through assimp
  assimp-utils       # `assimp info FILE`: what a rig file holds (meshes, bones, animations), for users and tests
  assimp-testmodels  # test data: the skinned characters of tests/rig, tests/blender and the rig configs (/usr/share/assimp/models)
  blender            # tests/blender: the real client: imports deform's .glb and evaluates rigs' armatures headless (blender -b)
  fonts-dejavu-core  # deform preview: the TrueType file its labels are drawn with (a path, not a font name: lib/raster/png_file.hpp)
  libsuitesparse-dev # lib/skinning (required): CHOLMOD factors the Poisson and influence-field systems of large meshes; also scripts/bench/bench_poisson_scale (docs/PERFORMANCE.md)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
