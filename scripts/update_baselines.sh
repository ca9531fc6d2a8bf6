#!/usr/bin/env bash
# Regenerate the baselines of the reference jobs (docs/FIGURES.md): every configs/figures/*.json is
# run as it is, with a fresh cache, and its written frames (meshes, images) replace
# data/baselines/<job>/, with a PROVENANCE line saying how they were made. The report is not kept
# (its timings change every run; tests/figures checks its figures on each fresh run).
#
#   bash scripts/update_baselines.sh [JOB ...]     (default: every configs/figures/*.json)
#
# DEFORM names the executable (default build/deform: bash scripts/build.sh first). Outputs go where the
# configs say, out/figures/<job>/ (not committed). Run it only for an intended change of a figure's
# output, and look at the new frames (deform preview) before committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
deform=${DEFORM:-build/deform}
[ -x "$deform" ] || { echo "update_baselines: no executable $deform (bash scripts/build.sh, or set DEFORM)" >&2; exit 2; }
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(configs/figures/*.json)
bash data-gen/debian_data.sh > /dev/null  # the wave strip's inputs (out/data/wave-strip)
cache=$(mktemp -d)
trap 'rm -rf "$cache"' EXIT
version=$("$deform" --version 2>/dev/null | head -1 || true)
commit=$(git rev-parse --short HEAD 2>/dev/null || echo "unknown commit")
for job in "${jobs[@]}"; do
  stem=$(basename "$job" .json)
  out=out/figures/$stem
  rm -rf "$out"
  "$deform" -q --cache "$cache" run "$job"
  dst=data/baselines/$stem
  rm -rf "$dst"
  mkdir -p "$dst"
  n=0
  for f in "$out/$stem".*; do
    case "$f" in
      *.obj|*.ply|*.exr) cp "$f" "$dst/"; n=$((n + 1)) ;;
    esac
  done
  [ "$n" -gt 0 ] || { echo "update_baselines: $job wrote no mesh or image under $out" >&2; exit 1; }
  echo "made by bash scripts/update_baselines.sh from configs/figures/$stem.json ($n files; $version, source at $commit)" > "$dst/PROVENANCE"
  echo "$dst: $n files, $(du -sh "$dst" | cut -f1)"
done
echo "data/baselines: $(du -sh data/baselines | cut -f1) in all (keep it under 2 MB)"
