#!/usr/bin/python3
"""Planar K beyond --max-memory (issue 10): an 8192 x 8192 Cauchy-Green frame with a 300-vertex cage.

The astronaut (Debian python3-skimage, 512 x 512) inside a 300-vertex cage, triangulated at a
`--density` of source pixels (default 0.5: about 600,000 points, a K of about 2.9 GB), mapped by a
target cage 16 times as large onto an 8192 x 8192 canvas. Two runs of frame 1 side by side, each
with its own fresh stage cache:
  whole    the default --max-memory (half of this machine's memory): K computed whole and cached
  blocked  --max-memory LIMIT (default 3G): K would take more than half of it, so every frame
           evaluates it a block of points at a time
Reports wall time, peak resident memory of the process (wait4's ru_maxrss, the figure
`/usr/bin/time -v` prints as "Maximum resident set size"; with /usr/bin/time present its line is
printed too), the blocking from the report, and whether the EXR and OBJ are byte-identical.
Usage: scripts/bench/max_memory.py build/deform [--limit 3G] [--density 0.5] [--keep]
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import filecmp

ASTRONAUT = "/usr/lib/python3/dist-packages/skimage/data/astronaut.png"


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def make_job(d, mode, density):
    n = 300
    cage = []
    for k in range(n):
        t = 2 * math.pi * k / n
        r = 200 + 30 * math.cos(5 * t)
        cage.append([256 + r * math.cos(t), 256 + r * math.sin(t)])
    # a similarity (scale 16, a turn of 10 degrees) about the centre plus a bend: Cauchy-Green
    # reproduces the similarity and bends the rest smoothly
    def target(z):
        x, y = z[0] - 256, z[1] - 256
        a = math.radians(10) + 0.2 * math.sin(math.pi * y / 460)
        return [4096 + 16 * (x * math.cos(a) - y * math.sin(a)), 4096 + 16 * (x * math.sin(a) + y * math.cos(a))]
    job = {"kind": "planar", "image": ASTRONAUT, "method": "cauchy-green", "cage": {"points": cage},
           "density": density, "keys": [{"frame": 1, "cage": [target(z) for z in cage]}],
           "cache": f"{d}/cache-{mode}",
           "output": {"image": f"{d}/{mode}/f.####.exr", "mesh": f"{d}/{mode}/f.####.obj",
                      "size": [8192, 8192], "pixel": "half", "report": f"{d}/{mode}/report.json"}}
    path = f"{d}/{mode}.json"
    with open(path, "w") as f:
        json.dump(job, f)
    return path


def run(cmd):
    """(wall s, peak RSS bytes, /usr/bin/time -v's line or '') of one process."""
    timev = os.path.exists("/usr/bin/time")
    full = (["/usr/bin/time", "-v"] if timev else []) + cmd
    t = time.perf_counter()
    proc = subprocess.Popen(full, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, ru = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    err = proc.stderr.read()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{err[-2000:]}")
    line = next((l.strip() for l in err.splitlines() if "Maximum resident set size" in l), "")
    return wall, ru.ru_maxrss * 1024, line  # ru_maxrss in KB (of the largest child: deform under time)


def main():
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        sys.exit(__doc__)
    exe = os.path.abspath(sys.argv[1])
    limit = arg("--limit", "3G")
    density = float(arg("--density", "0.5"))
    d = tempfile.mkdtemp(prefix="deform-maxmem-")
    rows = {}
    for mode, extra in (("whole", []), ("blocked", ["--max-memory", limit])):
        job = make_job(d, mode, density)
        wall, rss, line = run([exe, "run", job, "--frames", "1", "-q"] + extra)
        rep = json.load(open(f"{d}/{mode}/report.json"))["precompute"]
        rows[mode] = (wall, rss, line, rep)
    same_exr = filecmp.cmp(f"{d}/whole/f.0001.exr", f"{d}/blocked/f.0001.exr", shallow=False)
    same_obj = filecmp.cmp(f"{d}/whole/f.0001.obj", f"{d}/blocked/f.0001.obj", shallow=False)
    from_units = {"K": 1024, "M": 1024 ** 2, "G": 1024 ** 3, "T": 1024 ** 4}
    limit_bytes = float(limit[:-1]) * from_units[limit[-1].upper()] if limit[-1].upper() in from_units else float(limit)
    pts = rows["whole"][3]["points"]
    print(f"points {pts}, cage 300 vertices, K whole = {pts * 300 * 16 / 1e9:.2f} GB, limit {limit} = {limit_bytes / 1e9:.2f} GB")
    print("| run | wall s | peak RSS (GB) | under the limit | blocks |")
    print("|---|---|---|---|---|")
    for mode, (wall, rss, line, rep) in rows.items():
        b = rep.get("coordinates_in_blocks")
        blocks = f"{b['blocks']} of {b['points_per_block']} points" if b else "whole"
        under = "yes" if rss < limit_bytes else "no"
        print(f"| {mode} | {wall:.1f} | {rss / 1e9:.2f} | {under if mode == 'blocked' else '-'} | {blocks} |")
        if line:
            print(f"  /usr/bin/time -v ({mode}): {line}")
    print(f"EXR byte-identical: {same_exr}; OBJ byte-identical: {same_obj}")
    if "--keep" not in sys.argv:
        shutil.rmtree(d)
    else:
        print("kept", d)
    ok = same_exr and same_obj and rows["blocked"][1] < limit_bytes and rows["blocked"][3].get("coordinates_in_blocks")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
