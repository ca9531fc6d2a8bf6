#!/bin/bash
# Profile shares of the context frame against the Poisson frame (docs/PERFORMANCE.md, "Context
# method, fourth pass"): one `perf record` of each warm cost job that bench_context.py leaves behind,
# the frame's functions grouped and normalised by back_substitute, which does the same work in
# both frames, so that the load of a shared machine cancels out. Needs perf (linux-perf).
#
#   python3 scripts/bench/bench_context.py build/deform WORK cost     # once: jobs and warm caches
#   bash scripts/bench/profile_context.sh build/deform WORK [TAG]
set -euo pipefail
command -v perf >/dev/null || { echo "profile_context.sh needs perf (Debian: apt-get install linux-perf)" >&2; exit 2; }
DEFORM=$(realpath "$1")
WORK=$(realpath "$2")
TAG=${3:-profile}
for job in poisson context; do
  cd "$WORK/cost-$job"
  perf record -q -o "$WORK/perf-$TAG-$job.data" -g "$DEFORM" -q --threads 1 --cache cache run job.json \
    --frames 1-394x2 >/dev/null 2>&1
  perf report -i "$WORK/perf-$TAG-$job.data" --no-children --sort symbol -g none 2>/dev/null | grep -v "^#" |
    grep "%" >"$WORK/perf-$TAG-$job.txt"
done
python3 - "$WORK/perf-$TAG-poisson.txt" "$WORK/perf-$TAG-context.txt" <<'PY'
import re, sys
# Function groups of a frame (the OBJ writing, start-up and cache loading are left out).
groups = {
    "context kernel": ["blend_avx2", "blend_portable", "ContextRuntime::gradients", "rotation_times_decoded"],
    "wpsd": ["wpsd_weights", "context_anchor_weights"],
    "corner gather": ["solve_corner_terms"],
    "divergence": ["PoissonStitcher::divergence"],
    "shared": ["back_substitute", "PoissonStitcher::solve", "blend_rotations", "SparseMatrix<double, 1, int> const",
               "memset", "sincos", "quaternion_from_rotation_vector", "scalar_difference_op"],
}
work = []
for name, path in zip(("poisson", "context"), sys.argv[1:]):
    g = {k: 0.0 for k in groups}
    backsub = 0.0
    for line in open(path):
        m = re.match(r"\s*([\d.]+)%\s+\[(.)\]\s+(.*)", line)
        if not m:
            continue
        share, fn = float(m.group(1)), m.group(3)
        if "back_substitute" in fn:
            backsub += share
        for k, keys in groups.items():
            if any(x in fn for x in keys):
                g[k] += share
                break
    work.append(sum(g.values()) / backsub)
    print(name, " ".join("%s %.2f%%" % (k, v) for k, v in g.items() if v), "| frame work / back_substitute %.3f" % work[-1])
print("context frame work / Poisson frame work: %.3f" % (work[1] / work[0]))
PY
