#!/usr/bin/python3
"""Whole planar frames through `deform run` (map, rasterize, EXR write), two cases of issue 3:

  warp2048  the astronaut photo (512 x 512) in a 24-vertex cage, target cage scaled 4x with a bend,
            output frame 2048 x 2048 (target: under 0.5 s per frame on 2 cores)
  mls2000   a 2000 x 2000 image (the astronaut resized) warped by MLS with 64 control points
            (a public NumPy implementation reports 65 s; target: under 0.65 s). MLS is mapped at the
            vertices of a 16 px triangulation (smooth map; the per-pixel MLS warp of 4M points is
            bench_planar's "mls" row) and the image follows per triangle

Prints one markdown row per case with the medians of report.json's per-frame timings.
Usage: scripts/bench/planar_frames.py build/deform [--threads N] [--frames N] [case ...]
Needs Debian's python3-skimage (test image).
"""
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

ASTRONAUT = "/usr/lib/python3/dist-packages/skimage/data/astronaut.png"


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def warp2048(d, frames):
    n = 24
    cage = [[256 + 250 * math.cos(2 * math.pi * k / n), 256 + 250 * math.sin(2 * math.pi * k / n)] for k in range(n)]

    def target(z, s):
        x, y = z[0] - 256, z[1] - 256
        a = 0.25 * s * math.sin(math.pi * y / 500)
        return [1024 + 4 * (x * math.cos(a) - y * math.sin(a)), 1024 + 4 * (x * math.sin(a) + y * math.cos(a))]
    return {"kind": "planar", "image": ASTRONAUT, "method": "cauchy-green", "cage": {"points": cage}, "density": 8,
            "keys": [{"frame": 1, "cage": [target(z, 0.5) for z in cage]},
                     {"frame": frames, "cage": [target(z, 1.0) for z in cage]}],
            "output": {"image": d + "/f.####.exr", "size": [2048, 2048], "report": d + "/report.json"}}


def mls2000(d, frames):
    from skimage import io, transform
    img = d + "/astronaut2000.png"
    io.imsave(img, (transform.resize(io.imread(ASTRONAUT), (2000, 2000), order=1) * 255).astype("uint8"),
              check_contrast=False)
    cage = [[0.5, 0.5], [1999.5, 0.5], [1999.5, 1999.5], [0.5, 1999.5]]
    controls = [[125 + 250 * i, 125 + 250 * j] for j in range(8) for i in range(8)]
    moved = [[x + 60 * math.sin(y / 400), y + 60 * math.sin(x / 500)] for x, y in controls]
    return {"kind": "planar", "image": img, "method": "mls", "cage": {"points": cage}, "controls": controls,
            "density": 16, "keys": [{"frame": 1, "controls": moved}, {"frame": frames, "controls": moved}],
            "output": {"image": d + "/f.####.exr", "report": d + "/report.json"}}


def run(exe, name, make, threads, frames):
    with tempfile.TemporaryDirectory() as d:
        job = make(d, frames)
        with open(d + "/job.json", "w") as f:
            json.dump(job, f)
        subprocess.run([exe, "-q", "--threads", threads, "precompute", d + "/job.json"], check=True)
        t = time.time()
        subprocess.run([exe, "-q", "--threads", threads, "run", d + "/job.json"], check=True)
        wall = time.time() - t
        r = json.load(open(d + "/report.json"))
        fr = r["frames"]
        med = lambda k: statistics.median(x[k] for x in fr)
        size = os.path.getsize(d + "/f.0001.exr") / 1e6
        print(f"| {name} | {r['precompute']['points']} points, {r['precompute']['triangles']} triangles, "
              f"{threads} threads | map {med('map_ms'):.1f} ms, raster {med('raster_ms'):.1f} ms, EXR {med('exr_write_ms'):.1f} ms, "
              f"frame {med('frame_ms'):.1f} ms | {len(fr)} frames in {wall:.2f} s wall "
              f"({wall / len(fr) * 1000:.0f} ms/frame incl. start-up, {size:.1f} MB EXR) |")


def main():
    exe = sys.argv[1]
    threads = arg("--threads", "2")
    frames = int(arg("--frames", "8"))
    cases = [c for c in sys.argv[2:] if c in ("warp2048", "mls2000")] or ["warp2048", "mls2000"]
    for c in cases:
        run(exe, c, {"warp2048": warp2048, "mls2000": mls2000}[c], threads, frames)


if __name__ == "__main__":
    main()
