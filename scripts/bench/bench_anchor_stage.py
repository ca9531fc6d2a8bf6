#!/usr/bin/env python3
"""The anchors stage of configs/human-context.json (4 examples, 2% anchors), side by side with a baseline.

Usage: bench_anchor_stage.py DEFORM WORKDIR [BASELINE_DEFORM] [--reps N] [--threads T,T]

Each repetition runs `deform -q --threads T --cache FRESH run JOB --frames 1` with a fresh cache folder,
for the build and the baseline in turn (alternating, so that the machine's load falls on both), and
reads the report's precompute.anchors_ms, anchor_select_ms and anchor_vertex_fit_ms. Prints medians,
min-max and the baseline / build ratio of the medians, per thread count. With a baseline it also checks
that the anchors cache entry and frame 1 are byte-identical between the two (the stage must not change
the values)."""
import argparse
import filecmp
import glob
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIELDS = ("anchors_ms", "anchor_select_ms", "anchor_vertex_fit_ms", "process_cpu_ms")


def write_job(workdir, tag):
    """configs/human-context.json with absolute paths and outputs under WORKDIR/out-TAG."""
    src = os.path.join(ROOT, "configs", "human-context.json")
    job = json.load(open(src))
    base = os.path.dirname(src)
    absolute = lambda p: os.path.normpath(os.path.join(base, p))
    for key in ("rest", "skeleton", "handles"):
        job[key] = absolute(job[key])
    for e in job["examples"]:
        for key in e:
            e[key] = absolute(e[key])
    job["poses"]["dmat"] = absolute(job["poses"]["dmat"])
    out = os.path.join(workdir, "out-" + tag)
    job["output"] = {"mesh": os.path.join(out, "human.####.obj"), "report": os.path.join(out, "report.json")}
    path = os.path.join(workdir, "job-%s.json" % tag)
    json.dump(job, open(path, "w"), indent=1)
    return path, out


def run_once(deform, job, out, cache, threads):
    shutil.rmtree(cache, ignore_errors=True)
    shutil.rmtree(out, ignore_errors=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([deform, "-q", "--threads", str(threads), "--cache", cache, "run", job, "--frames", "1"], check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = json.load(open(os.path.join(out, "report.json")))["precompute"]
    row = {k: p[k] for k in FIELDS if k in p}
    # CPU of the whole run (precompute, anchors, one frame): less sensitive to other processes' load
    # than the wall times, and only the anchors stage differs between the builds.
    row["process_cpu_ms"] = 1000.0 * ((after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime))
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("deform")
    ap.add_argument("workdir")
    ap.add_argument("baseline", nargs="?")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--threads", default="1,2")
    a = ap.parse_args()
    os.makedirs(a.workdir, exist_ok=True)
    builds = [("build", os.path.abspath(a.deform))]
    if a.baseline:
        builds.append(("baseline", os.path.abspath(a.baseline)))
    jobs = {tag: write_job(a.workdir, tag) for tag, _ in builds}
    for threads in [int(t) for t in a.threads.split(",")]:
        samples = {tag: [] for tag, _ in builds}
        for _ in range(a.reps):
            for tag, exe in builds:
                job, out = jobs[tag]
                samples[tag].append(run_once(exe, job, out, os.path.join(a.workdir, "cache-" + tag), threads))
        print("### %d thread(s), %d runs each (load %.2f at the end)\n" % (threads, a.reps, os.getloadavg()[0]))
        print("| build | " + " | ".join("%s median (min-max)" % f for f in FIELDS) + " |")
        print("|---|" + "---|" * len(FIELDS))
        med = {}
        for tag, _ in builds:
            cells = []
            for f in FIELDS:
                v = [s[f] for s in samples[tag]]
                med[(tag, f)] = statistics.median(v)
                cells.append("%.0f (%.0f-%.0f)" % (med[(tag, f)], min(v), max(v)))
            print("| %s | %s |" % (tag, " | ".join(cells)))
        if a.baseline:
            print("| baseline / build | " + " | ".join("%.2fx" % (med[("baseline", f)] / med[("build", f)]) for f in FIELDS) + " |")
        print()
    if a.baseline:
        same = True
        entries = {tag: sorted(glob.glob(os.path.join(a.workdir, "cache-" + tag, "skeletal-anchors-*"))) for tag, _ in builds}
        if len(entries["build"]) != 1 or len(entries["baseline"]) != 1 or \
           os.path.basename(entries["build"][0]) != os.path.basename(entries["baseline"][0]) or \
           not filecmp.cmp(entries["build"][0], entries["baseline"][0], shallow=False):
            same = False
        frames = [os.path.join(jobs[tag][1], "human.0001.obj") for tag, _ in builds]
        if not filecmp.cmp(frames[0], frames[1], shallow=False):
            same = False
        print("anchors cache entry and frame 1 byte-identical to the baseline: %s" % ("yes" if same else "NO"))
        return 0 if same else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
