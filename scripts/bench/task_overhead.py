#!/usr/bin/python3
"""Per-task overhead of a farm task (issue 10): what a one-frame warm `deform run` pays beyond its frame.

  planar2048  2048 x 2048 Cauchy-Green job: the astronaut (512 x 512) in a 150-vertex cage, ~62,700
              points (a ~150 MB coordinate entry); target: setup under 10% of a 25-frame chunk
  human       the human skeletal job (configs/human-poisson.json, Poisson); target: setup under 10%
              of a 100-frame chunk

For each case, with the stage cache warm (one `deform precompute` first) and the page cache warm,
CPU time (user + system, from wait4) of whole processes, one thread by default:
  start      process start: `deform --version` (shared libraries, OpenImageIO's among them)
  one-frame  `deform run --frames 1`
  chunk      `deform run --frames 1-N` (N = 25 planar, 100 skeletal)
  per frame  (chunk - one-frame) / (N - 1)
  setup      one-frame - start - per frame: loading inputs and the cache entry, building the rest
The runs are interleaved in rounds (start, one-frame, chunk in every other round) and the differences
taken within a round. Prints one markdown row per case; medians of --repeat rounds (default 5), of
the differences for per frame and setup, wall times beside.
Usage: scripts/bench/task_overhead.py build/deform [--threads N] [--repeat N] [case ...]

  start       process start beside a previous binary (issue 17: OpenImageIO loaded only by image
              tasks): `deform --version`, `validate` of the hand and the human skeletal jobs and the
              human's one-frame warm run, wall and CPU, medians of --repeat interleaved rounds of both executables:
              scripts/bench/task_overhead.py build/deform --before OLD_DEFORM [--repeat N] start
"""
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ASTRONAUT = "/usr/lib/python3/dist-packages/skimage/data/astronaut.png"


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def planar2048(d):
    n = 150
    cage = [[256 + 250 * math.cos(2 * math.pi * k / n), 256 + 250 * math.sin(2 * math.pi * k / n)] for k in range(n)]

    def target(z, s):
        x, y = z[0] - 256, z[1] - 256
        a = 0.25 * s * math.sin(math.pi * y / 500)
        return [1024 + 4 * (x * math.cos(a) - y * math.sin(a)), 1024 + 4 * (x * math.sin(a) + y * math.cos(a))]
    job = {"kind": "planar", "image": ASTRONAUT, "method": "cauchy-green", "cage": {"points": cage}, "density": 2.8,
           "keys": [{"frame": 1, "cage": [target(z, 0.5) for z in cage]},
                    {"frame": 25, "cage": [target(z, 1.0) for z in cage]}],
           "cache": d + "/cache",
           "output": {"image": d + "/out/f.####.exr", "size": [2048, 2048], "report": d + "/out/report.json"}}
    path = d + "/planar.json"
    with open(path, "w") as f:
        json.dump(job, f)
    return path, 25, ["map_ms", "raster_ms", "exr_write_ms"], "frame_ms"


def human(d):
    job = json.load(open(ROOT + "/configs/human-poisson.json"))
    for k in ("rest", "skeleton", "handles"):
        job[k] = os.path.normpath(os.path.join(ROOT, "configs", job[k]))
    job["poses"]["dmat"] = os.path.normpath(os.path.join(ROOT, "configs", job["poses"]["dmat"]))
    job["cache"] = d + "/cache"
    job["output"] = {"mesh": d + "/out/human.####.obj", "report": d + "/out/report.json"}
    path = d + "/human.json"
    with open(path, "w") as f:
        json.dump(job, f)
    return path, 100, ["solve_ms", "write_ms"], None


def timed(cmd):
    """(wall seconds, CPU seconds user + system) of one child process."""
    t = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, ru = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"failed: {' '.join(cmd)}")
    return wall, ru.ru_utime + ru.ru_stime


def run(exe, name, make, threads, repeat):
    # CPU time (user + system) of whole processes on one thread is the measure: on a shared, loaded
    # machine wall times stretch with the load, CPU times much less. per frame = the chunk run's CPU
    # time minus the one-frame run's, over the further frames; setup = one-frame run - start - frame.
    with tempfile.TemporaryDirectory() as d:
        job, chunk, _, _ = make(d)
        base = [exe, "-q", "--threads", threads]
        subprocess.run(base + ["precompute", job], check=True)
        entry = sum(os.path.getsize(os.path.join(d, "cache", f)) for f in os.listdir(d + "/cache")) / 1e6
        med = lambda xs: statistics.median(xs)
        # Interleaved (start, one-frame[, chunk]) rounds, differences taken within a round: the load
        # of the other processes on this shared machine drifts over seconds, and a difference of two
        # runs made back to back cancels most of it (medians of separate series did not: a setup of
        # ~100 ms is the difference of two ~600 ms process times).
        start, one, full, frames = [], [], [], []
        for k in range(repeat):
            start.append(timed([exe, "--version"]))
            shutil.rmtree(d + "/out", ignore_errors=True)
            one.append(timed(base + ["run", job, "--frames", "1"]))
            if k < max(1, repeat // 2):
                shutil.rmtree(d + "/out", ignore_errors=True)
                full.append(timed(base + ["run", job, "--frames", f"1-{chunk}"]))
                frames.append((full[-1][1] - one[-1][1]) / (chunk - 1))
        s_cpu, o_cpu, f_cpu = med(x[1] for x in start), med(x[1] for x in one), med(x[1] for x in full)
        per_frame = med(frames)
        setup = med(o[1] - s[1] for s, o in zip(start, one)) - per_frame
        share = setup / (chunk * per_frame)
        print(f"| {name} | {entry:.0f} MB cache entry, {threads} thread(s) | {s_cpu * 1000:.0f} ms "
              f"(wall {med(x[0] for x in start) * 1000:.0f}) | {o_cpu * 1000:.0f} ms (wall {med(x[0] for x in one) * 1000:.0f}) | "
              f"{setup * 1000:.0f} ms | {per_frame * 1000:.1f} ms | {f_cpu:.2f} s (wall {med(x[0] for x in full):.2f} s) | "
              f"**{100 * share:.1f}%** of the {chunk} frames ({setup / per_frame:.1f} frames) |")


def start(exes, threads, repeat):
    """Rows of process start, validate and a one-frame warm skeletal run for each executable."""
    with tempfile.TemporaryDirectory() as d:
        job, _, _, _ = human(d)
        subprocess.run([exes[0], "-q", "--threads", threads, "precompute", job], check=True)
        hand = os.path.join(ROOT, "configs", "hand-poisson.json")
        cmds = {"`deform --version`": lambda e: [e, "--version"],
                "`validate` of the hand skeletal job (configs/hand-poisson.json)": lambda e: [e, "-q", "validate", hand],
                "`validate` of the human skeletal job (its condition estimate included)": lambda e: [e, "-q", "validate", job],
                "one-frame warm skeletal run (human, Poisson)": lambda e: [e, "-q", "--threads", threads, "run", job, "--frames", "1"]}
        got = {(m, e): [] for m in cmds for e in exes}
        for _ in range(repeat):  # interleaved: the machine's load drifts over seconds
            for e in exes:
                for m, c in cmds.items():
                    shutil.rmtree(d + "/out", ignore_errors=True)
                    got[(m, e)].append(timed(c(e)))
        med = statistics.median
        print("| measure | " + " | ".join(f"`{e}` wall (CPU)" for e in exes) + " |")
        print("|---|" + "---|" * len(exes))
        for m in cmds:
            cells = [f"{med(x[0] for x in got[(m, e)]) * 1000:.0f} ms ({med(x[1] for x in got[(m, e)]) * 1000:.0f} ms)" for e in exes]
            print(f"| {m} | " + " | ".join(cells) + " |")


def main():
    exe = sys.argv[1]
    threads = arg("--threads", "1")
    repeat = int(arg("--repeat", "5"))
    if "start" in sys.argv[2:]:
        before = arg("--before", None)
        start(([before] if before else []) + [exe], threads, repeat)
        return
    cases = [c for c in sys.argv[2:] if c in ("planar2048", "human")] or ["planar2048", "human"]
    print("| case | shape | process start, CPU | one-frame warm run, CPU | setup (run - start - frame) | per frame | chunk run, CPU | setup share |")
    print("|---|---|---|---|---|---|---|---|")
    for c in cases:
        run(exe, c, {"planar2048": planar2048, "human": human}[c], threads, repeat)


if __name__ == "__main__":
    main()
