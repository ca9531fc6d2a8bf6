#!/usr/bin/env bash
# Extract the meshes that configs/ and tests use from Debian's libcgal-demo into out/data/
# (never committed). Idempotent: existing files are kept. Run by scripts/demo.sh and scripts/test.sh.
set -euo pipefail
top="$(cd "$(dirname "$0")/.." && pwd)"
dest="$top/out/data"
tarball=/usr/share/doc/libcgal-dev/data.tar.gz
[ -f "$tarball" ] || { echo "missing $tarball: run scripts/install_deps.sh (Debian package libcgal-demo)" >&2; exit 1; }
mkdir -p "$dest"
for m in armadillo; do
  if [ ! -f "$dest/$m.off" ]; then
    tmp="$(mktemp -d "$dest/.extract.XXXXXX")"
    tar xzf "$tarball" -C "$tmp" "data/meshes/$m.off"
    mv "$tmp/data/meshes/$m.off" "$dest/$m.off"
    rm -rf "$tmp"
  fi
done
# Synthetic skeletal cases with analytic answers (plain Python, no Debian data needed): the wave strip of
# thesis Figure 2.6 and the bending arm (configs/wave-strip-*.json, configs/arm-*.json).
[ -f "$dest/wave-strip/truth360.obj" ] || python3 "$top/data-gen/wave_strip.py" "$dest/wave-strip"
[ -f "$dest/bending-arm/truth135.obj" ] || python3 "$top/data-gen/bending_arm.py" "$dest/bending-arm"
# Skinned characters of Debian's assimp-testmodels for the rig configs (configs/rig-*.json), copied
# as they are into out/data/rig/ (a rig config then runs from the repository like the others).
models=/usr/share/assimp/models
if [ -d "$models" ]; then
  mkdir -p "$dest/rig"
  for f in FBX/animation_with_skeleton.fbx FBX/huesitos.fbx X/BCN_Epileptic.X glTF2/simple_skin/simple_skin.gltf; do
    [ -f "$dest/rig/$(basename "$f")" ] || cp "$models/$f" "$dest/rig/"
  done
else
  echo "note: $models missing (Debian package assimp-testmodels): the rig configs cannot run" >&2
fi
