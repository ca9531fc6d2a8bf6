#!/usr/bin/env python3
"""Time of the automatic refinement (docs/PERFORMANCE.md, "Automatic refinement's time"): the
sinusoidal bar (configs/bar-triangle-conformal.json) with "refine": "automatic" (tolerance 1e-6),
mesh and report outputs only, run with a fresh cache by each binary in turn (alternating, so that
the load of a shared machine affects both alike). Prints per run the report's precompute_ms, the
candidate chosen (s, residual, met), the candidates solved and skipped, then the medians and ratio.

    python3 scripts/bench/auto_refine.py NEW_DEFORM BASELINE_DEFORM [RUNS=3] [WORK=out/bench-auto-refine]
"""
import json, os, shutil, statistics, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
config = os.path.join(here, "..", "..", "configs", "bar-triangle-conformal.json")
binaries = [os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 3
work = os.path.abspath(sys.argv[4] if len(sys.argv) > 4 else "out/bench-auto-refine")
os.makedirs(work, exist_ok=True)
job = json.load(open(config))
job["refine"] = "automatic"
job["output"] = {"mesh": "out/bar.####.obj", "report": "out/report.json"}
ms = {b: [] for b in binaries}
for run in range(runs):
    for name, b in zip(("new", "baseline"), binaries):
        d = os.path.join(work, name)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        with open(os.path.join(d, "job.json"), "w") as f:
            json.dump(job, f)
        subprocess.run([b, "-q", "--cache", "cache", "run", "job.json"], cwd=d, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        pre = json.load(open(os.path.join(d, "out", "report.json")))["precompute"]
        r = pre["refinement"]
        tried = r["tried"].split("; ")
        skipped = sum("skipped" in t for t in tried)
        ms[b].append(pre["precompute_ms"])
        print(f"run {run} {name:8s} precompute_ms {pre['precompute_ms']:8.0f}  chosen {r['mode']} {r['pieces']} "
              f"pieces {r['levels']} levels s={r['s']} residual {r['residual']:.3g} met={r['met']}  "
              f"solved {len(tried) - skipped} skipped {skipped}", flush=True)
new, base = (statistics.median(ms[b]) for b in binaries)
print(f"median precompute_ms: new {new:.0f}, baseline {base:.0f}, baseline/new {base / new:.1f}x")
