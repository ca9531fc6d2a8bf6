#!/usr/bin/env bash
# Build and run every benchmark side by side in one run; prints the markdown rows that
# docs/PERFORMANCE.md records. Run on an otherwise idle machine; rows quote medians.
#   bash scripts/bench/run.sh [output.md]
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-/dev/stdout}"
bash scripts/build.sh > /dev/null
bench=build/scripts/bench
{
  echo "## Run of $(date -u +%Y-%m-%d) on $(nproc) cores ($(uname -m)), load $(cut -d' ' -f1 /proc/loadavg)"
  echo
  echo "### Memory bandwidth and planar coordinates (bench_planar)"
  "$bench/bench_planar"
  echo
  if [ -x "$bench/bench_conformal" ]; then
    echo "### Conformal maps: precompute vs SVD, per frame, L-shape vs P1 FEM (bench_conformal)"
    "$bench/bench_conformal"
    echo
  fi
  echo "### Raster: warp + EXR of a 2048 x 2048 frame (bench_raster)"
  "$bench/bench_raster" 5
  echo
  echo "### Whole planar frames through deform run (planar_frames.py)"
  echo "| case | shape | per-frame medians | sequence |"
  echo "|---|---|---|---|"
  /usr/bin/python3 scripts/bench/planar_frames.py build/deform --threads 2
  echo
  echo "### Skeletal: factor, per frame, quality, OBJ writing (bench_skinning)"
  "$bench/bench_skinning"
  echo
  echo "### OBJ writer (bench_obj_writer)"
  "$bench/bench_obj_writer"
  echo
  echo "### Previews: 2048 x 2048 armadillo beside its OBJ write (bench_preview)"
  "$bench/bench_preview"
  echo
  echo "### Pin modes on the human (bench_pin_modes)"
  "$bench/bench_pin_modes"
  if [ -x "$bench/baseline_cgal_arap" ]; then
    echo
    echo "### Baseline: one ARAP iteration of CGAL Surface_mesh_deformation (baseline_cgal_arap)"
    "$bench/baseline_cgal_arap"
  fi
  echo
  echo "### Whole human sequence through deform run (394 frames, OBJ writing included, 2 threads)"
  job=configs/human-poisson.json
  ./build/deform -q precompute "$job"
  /usr/bin/python3 - "$job" <<'PY'
import statistics, subprocess, sys, time
t = []
for _ in range(3):
    s = time.time()
    subprocess.run(["./build/deform", "-q", "--threads", "2", "run", sys.argv[1]], check=True)
    t.append(time.time() - s)
print(f"| {sys.argv[1]}, 394 frames | median of 3 runs: {statistics.median(t):.2f} s wall (min {min(t):.2f} s) |")
PY
  if command -v blender >/dev/null && [ -d /usr/share/assimp/models ]; then
    echo
    echo "### Rig frames: asset vs harmonic weights, deform vs Blender (issue 16)"
    python3 scripts/bench/rig_vs_blender.py ./build/deform --repeat 5
  fi
} | tee "$out"
