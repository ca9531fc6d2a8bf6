#!/usr/bin/python3
"""Context method on the human (thesis 2.3.3-2.6), driven through `deform run` so that every figure is
what a user gets. Prints markdown rows for docs/PERFORMANCE.md ("Context method" section):
  - reproduction at the examples' poses with 100% anchors, pins "translation" and "root-handle"
  - leave-one-out: 3 examples encoded, posed to the 4th's pose, error to the true 4th example, for
    context (100% and 2% anchors) vs poisson vs lbs vs dqs vs psd (displacement pose-space deformation
    on the same 3 examples, [LCF00])
  - compactness: RMS distance to the 100% result over 20 animation frames and the 4 example poses for
    anchor fractions 0.5%, 1%, 2%, 5%; stored scalars 9 x examples x anchors; anchor-stage time per example
    (selection, and the anchor values' vertex-space fit with the examples' stitched error before and after it)
  - per-frame cost: median solve_ms of context (2%) over poisson on the same frames, same run
Errors are RMS vertex distances after removing the mean translation, over the bounding-box diagonal.

  python3 scripts/bench/bench_context.py [build/deform] [workdir] [cost [BASELINE]]   (cost: only the per-frame rows)
  python3 scripts/bench/bench_context.py [build/deform] [workdir] loo [METHOD ...]   (only the leave-one-out
                                                                                     table, these columns)
With BASELINE (another build of deform, e.g. of an earlier commit), the per-frame rows are measured for
both binaries in the same run, their runs interleaved (a row each, and the ratio of their context
frames), so that both see the same load.
"""
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

TOP = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DEFORM = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else os.path.join(TOP, "build", "deform")
WORK = os.path.abspath(sys.argv[2]) if len(sys.argv) > 2 else os.path.join(TOP, "out", "bench-context")
H = os.path.join(TOP, "data", "skinning", "context-aware")


def vertices(path):
    with open(path) as f:
        return [tuple(map(float, l.split()[1:4])) for l in f if l.startswith("v ")]


def rms_over_diagonal(a, b):
    n = len(b)
    d = [(x[0] - y[0], x[1] - y[1], x[2] - y[2]) for x, y in zip(a, b)]
    m = [sum(t[i] for t in d) / n for i in range(3)]
    s = sum((t[0] - m[0]) ** 2 + (t[1] - m[1]) ** 2 + (t[2] - m[2]) ** 2 for t in d) / n
    lo = [min(t[i] for t in b) for i in range(3)]
    hi = [max(t[i] for t in b) for i in range(3)]
    return math.sqrt(s) / math.sqrt(sum((hi[i] - lo[i]) ** 2 for i in range(3)))


def read_dmat_rows(path):
    tok = open(path).read().split()
    c, r = int(tok[0]), int(tok[1])
    v = list(map(float, tok[2:]))
    return [[v[k * r + i] for k in range(c)] for i in range(r)]


def write_dmat_rows(path, rows):
    with open(path, "w") as f:
        f.write("%d %d\n" % (len(rows[0]), len(rows)))
        for k in range(len(rows[0])):
            for row in rows:
                f.write(repr(row[k]) + "\n")


def run(name, poses, method, examples=(), anchors=None, pin="translation", frames=None, keep_cache=False,
        deform=None):
    d = os.path.join(WORK, name)
    if keep_cache and os.path.isdir(d + "/cache"):
        shutil.rmtree(d + "/f", ignore_errors=True)
    else:
        shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d, exist_ok=True)
    job = {"kind": "skeletal", "rest": H + "/rest.obj", "skeleton": H + "/skeleton.tgf",
           "handles": H + "/handles.dmat", "poses": {"dmat": poses}, "method": method, "pin": pin,
           "output": {"mesh": d + "/f.####.obj", "report": d + "/report.json"}}
    if method in ("context", "psd"):
        job["examples"] = [{"mesh": "%s/eg%d.obj" % (H, e), "pose": "%s/eg%d.dmat" % (H, e)} for e in examples]
        if method == "context":
            job["anchors"] = anchors
    with open(d + "/job.json", "w") as f:
        json.dump(job, f)
    cmd = [deform or DEFORM, "-q", "--threads", "1", "--cache", d + "/cache", "run", d + "/job.json"]
    if frames:
        cmd += ["--frames", frames]
    subprocess.run(cmd, check=True)
    with open(d + "/report.json") as f:
        return d, json.load(f)


def frame(d, i):
    return vertices("%s/f.%04d.obj" % (d, i))


LOO_COLUMNS = (("c100", "context 100%", "context", {"fraction": 1.0}), ("c2", "context 2%", "context", {"fraction": 0.02}),
               ("poisson", "poisson", "poisson", None), ("lbs", "lbs", "lbs", None), ("dqs", "dqs", "dqs", None),
               ("psd", "psd", "psd", None))


def leave_one_out(eg, only=()):
    """The leave-one-out table; `only`: column names (c100 c2 poisson lbs dqs psd), default all."""
    cols = [c for c in LOO_COLUMNS if not only or c[0] in only]
    print("\n### Leave-one-out (3 examples encoded, posed to the 4th example's pose)\n")
    print("| held out | %s |\n|---|%s" % (" | ".join(c[1] for c in cols), "---|" * len(cols)))
    for k in range(4):
        others = [e for e in range(4) if e != k]
        pose = "%s/eg%d.dmat" % (H, k)
        cells = []
        for name, _, method, anchors in cols:
            d, _ = run("loo%d-%s" % (k, name), pose, method, others, anchors)
            cells.append("%.3g" % rms_over_diagonal(frame(d, 1), eg[k]))
        print("| eg%d | %s |" % (k, " | ".join(cells)))


def main():
    os.makedirs(WORK, exist_ok=True)
    if len(sys.argv) > 3 and sys.argv[3] == "cost":
        cost(H + "/pose.dmat", baseline=os.path.abspath(sys.argv[4]) if len(sys.argv) > 4 else None)
        return
    eg = [vertices("%s/eg%d.obj" % (H, e)) for e in range(4)]
    if len(sys.argv) > 3 and sys.argv[3] == "loo":
        leave_one_out(eg, sys.argv[4:])
        return
    stacked = os.path.join(WORK, "examples.dmat")
    rows = []
    for e in range(4):
        rows += read_dmat_rows("%s/eg%d.dmat" % (H, e))
    write_dmat_rows(stacked, rows)
    print("### Reproduction at the example poses (all 4 examples, 100% anchors)\n")
    print("| pin | eg0 | eg1 | eg2 | eg3 |\n|---|---|---|---|---|")
    for pin in ("translation", "root-handle"):
        d, _ = run("repro-" + pin, stacked, "context", range(4), {"fraction": 1.0}, pin)
        print("| %s | %s |" % (pin, " | ".join("%.2g" % rms_over_diagonal(frame(d, e + 1), eg[e]) for e in range(4))))
    leave_one_out(eg)
    print("\n### Compactness (4 examples; 20 animation frames 1-381x20)\n")
    anim = H + "/pose.dmat"
    frames = "1-381x20"
    ref, ref_report = run("anim-100", anim, "context", range(4), {"fraction": 1.0}, frames=frames)
    ids = [f["frame"] for f in ref_report["frames"]] if "frame" in ref_report["frames"][0] else list(range(1, 382, 20))
    ref_frames = {i: frame(ref, i) for i in ids}
    print("| anchors | count | stored scalars | RMS to 100% (max over frames) | RMS to 100% (median) | anchor stage s/example (wall) | selection s/example (CPU) | vertex fit s/example (wall) | examples' RMS field fit -> vertex fit (max) | per-frame solve ms (median) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    solve = {}
    for frac in (0.005, 0.01, 0.02, 0.05):
        d, rep = run("anim-%g" % frac, anim, "context", range(4), {"fraction": frac}, frames=frames)
        errs = [rms_over_diagonal(frame(d, i), ref_frames[i]) for i in ids]
        p = rep["precompute"]
        solve[frac] = statistics.median(f["solve_ms"] for f in rep["frames"])
        print("| %.1f%% | %d | %d | %.2e | %.2e | %.2f | %.2f | %.2f | %.2e -> %.2e | %.2f |" % (
            100 * frac, p["anchors"], p["anchor_stored_scalars"], max(errs), statistics.median(errs),
            p["anchors_ms"] / 4000.0, p["anchor_select_cpu_ms"] / 4000.0, p["anchor_vertex_fit_ms"] / 4000.0,
            p["anchor_vertex_fit_rms_start"], p["anchor_vertex_fit_rms"], solve[frac]))
    p = ref_report["precompute"]
    print("| 100%% | %d | %d | 0 | 0 | %.2f | %.2f | 0 | (exact) | %.2f |" % (p["anchors"], p["anchor_stored_scalars"], p["anchors_ms"] / 4000.0,
                                                        p["anchor_select_cpu_ms"] / 4000.0,
                                                        statistics.median(f["solve_ms"] for f in ref_report["frames"])))
    cost(anim)


def cost(anim, reps=5, baseline=None):
    """Per-frame solve cost, poisson and context (2%) alternating `reps` times on frames 1-394x4 (the
    anchors stage is cached after the first context run, so only solves are timed). The machine is
    shared and its load drifts: wall-clock medians are printed, but the ratio is taken from the
    solving thread's CPU time (`solve_thread_cpu_ms`; --threads 1 runs the whole solve on it), median
    over frames per run, then the median of the per-pair ratios (with their range). With a baseline
    binary, each pair of runs is followed by the same pair with the baseline."""
    binaries = [("this build", DEFORM)] + ([("baseline", baseline)] if baseline else [])
    if baseline:
        reps = max(reps, 7)
    print("\n### Per-frame cost (frames 1-394x4, one thread, %d alternating pairs)\n" % reps)
    m = {b: {"pw": [], "cw": [], "pc": [], "cc": [], "ratios": [], "whole": []} for b, _ in binaries}
    for rep in range(reps):
        for b, exe in binaries:
            tag = "" if b == "this build" else "-baseline"
            _, prep = run("cost-poisson" + tag, anim, "poisson", frames="1-394x4", deform=exe)
            _, crep = run("cost-context" + tag, anim, "context", range(4), {"fraction": 0.02}, frames="1-394x4",
                          keep_cache=True, deform=exe)
            r = m[b]
            r["pw"].append(statistics.median(f["solve_ms"] for f in prep["frames"]))
            r["cw"].append(statistics.median(f["solve_ms"] for f in crep["frames"]))
            r["pc"].append(statistics.median(f["solve_thread_cpu_ms"] for f in prep["frames"]))
            r["cc"].append(statistics.median(f["solve_thread_cpu_ms"] for f in crep["frames"]))
            r["ratios"].append(r["cc"][-1] / r["pc"][-1])
            # The whole frame as a farm task pays it: the solve and the OBJ written after it (same thread).
            r["whole"].append(statistics.median(f["solve_thread_cpu_ms"] + f["write_ms"] for f in crep["frames"]) /
                              statistics.median(f["solve_thread_cpu_ms"] + f["write_ms"] for f in prep["frames"]))
    print("| binary | poisson solve ms wall / CPU | context 2% solve ms wall / CPU | ratio (CPU, median of pairs) | ratio range "
          "| whole frame ratio (solve CPU + OBJ write) | range |")
    print("|---|---|---|---|---|---|---|")
    for b, _ in binaries:
        r = m[b]
        print("| %s | %.2f / %.2f | %.2f / %.2f | %.2f | %.2f-%.2f | %.2f | %.2f-%.2f |" % (
            b, statistics.median(r["pw"]), statistics.median(r["pc"]), statistics.median(r["cw"]), statistics.median(r["cc"]),
            statistics.median(r["ratios"]), min(r["ratios"]), max(r["ratios"]), statistics.median(r["whole"]),
            min(r["whole"]), max(r["whole"])))
    if baseline:
        after = [a / b for a, b in zip(m["this build"]["cc"], m["baseline"]["cc"])]
        print("\nContext frame CPU, this build over the baseline (median of the %d neighbouring pairs): %.2f (%.2f-%.2f)"
              % (reps, statistics.median(after), min(after), max(after)))


if __name__ == "__main__":
    main()
