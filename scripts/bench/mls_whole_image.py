#!/usr/bin/python3
"""Whole-image MLS (issue 19): `deform run` of a job without a cage on a 2000 x 2000 image with 64
controls, each variant (affine, similarity, rigid), against a vectorised NumPy implementation of the
same variant, in the same run.

  deform  a grid every --grid px over the image mapped forward by the variant (the job's `density`),
          the image drawn by deform's triangle rasterizer (4 x 4 coverage samples, anisotropic
          filter) and written as EXR: the wall time of the whole process, fresh cache (precompute
          included), and the report's precompute_ms + map_ms (the MLS part alone)
  numpy   what the public NumPy tools do (Jarvis73/Moving-Least-Squares' grid mode): MLS with p and q
          swapped (the usual approximation of the inverse) at the same grid over the output, the
          source positions bilinearly upsampled to every pixel, the image sampled bilinearly; the
          MLS at the grid timed alone too (the MLS part alone)

A check in the same run: deform's mesh vertices (one extra run with an OBJ) against the NumPy
forward map at the grid points, max |difference| in px.

Prints one markdown row per variant: medians of --repeat runs and the ratios numpy / deform.
Usage: scripts/bench/mls_whole_image.py build/deform [--threads N] [--repeat N] [--grid PX] [variant ...]
Needs Debian's python3-numpy and python3-skimage (the astronaut photo, resized).
"""
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ASTRONAUT = "/usr/lib/python3/dist-packages/skimage/data/astronaut.png"
SIZE = 2000


def arg(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


def controls():
    p = [[125 + 250 * i, 125 + 250 * j] for j in range(8) for i in range(8)]
    q = [[x + 60 * math.sin(y / 400), y + 60 * math.sin(x / 500)] for x, y in p]
    return np.array(p, float), np.array(q, float)


def mls(variant, p, q, v, alpha=1.0):
    """Schaefer et al. 2006 at the points v (m x 2), vectorised over points and controls."""
    d2 = ((p[None, :, :] - v[:, None, :]) ** 2).sum(-1)
    w = 1.0 / np.maximum(d2, 1e-20)
    if alpha != 1.0:  # a pow per weight only where needed (deform skips it too)
        w = w ** alpha
    ws = w.sum(1)
    ps = (w @ p) / ws[:, None]
    qs = (w @ q) / ws[:, None]
    ph = p[None, :, :] - ps[:, None, :]
    qh = q[None, :, :] - qs[:, None, :]
    vp = v - ps
    if variant == "affine":
        wph = (w[:, :, None] * ph).transpose(0, 2, 1)  # g x 2 x n
        m = np.linalg.solve(wph @ ph, wph @ qh)  # S^-1 sum w p^T q^, g x 2 x 2
        return (vp[:, None, :] @ m)[:, 0, :] + qs
    phc = ph[..., 0] + 1j * ph[..., 1]
    n = (w * (qh[..., 0] + 1j * qh[..., 1]) * np.conj(phc)).sum(1)
    scale = (w * np.abs(phc) ** 2).sum(1) if variant == "similarity" else np.abs(n)
    f = (vp[:, 0] + 1j * vp[:, 1]) * n / scale
    return np.stack([f.real, f.imag], 1) + qs


def grid_points(step):
    xs = np.minimum(np.arange(0, math.ceil(SIZE / step) + 1) * step, SIZE).astype(float)
    gx, gy = np.meshgrid(xs, xs)
    return xs, np.stack([gx.ravel(), gy.ravel()], 1)


def numpy_warp(variant, img, p, q, step):
    """Inverse MLS (p and q swapped) at the grid, upsampled bilinearly, bilinear image lookup."""
    xs, g = grid_points(step)
    t0 = time.time()
    src = mls(variant, q, p, g).reshape(len(xs), len(xs), 2)
    t_mls = time.time() - t0
    c = np.arange(SIZE) + 0.5  # pixel centres
    i = np.minimum(np.searchsorted(xs, c, side="right") - 1, len(xs) - 2)
    t = (c - xs[i]) / (xs[i + 1] - xs[i])
    iy, ix = i[:, None], i[None, :]
    ty, tx = t[:, None, None], t[None, :, None]
    s = ((1 - ty) * ((1 - tx) * src[iy, ix] + tx * src[iy, ix + 1]) +
         ty * ((1 - tx) * src[iy + 1, ix] + tx * src[iy + 1, ix + 1])) - 0.5
    x0 = np.clip(np.floor(s[..., 0]).astype(int), 0, SIZE - 2)
    y0 = np.clip(np.floor(s[..., 1]).astype(int), 0, SIZE - 2)
    fx = np.clip(s[..., 0] - x0, 0, 1)[..., None]
    fy = np.clip(s[..., 1] - y0, 0, 1)[..., None]
    out = ((1 - fy) * ((1 - fx) * img[y0, x0] + fx * img[y0, x0 + 1]) +
           fy * ((1 - fx) * img[y0 + 1, x0] + fx * img[y0 + 1, x0 + 1]))
    return out, t_mls


def job(d, image, variant, p, q, step, mesh):
    out = {"image": d + "/w.####.exr", "report": d + "/report.json"}
    if mesh:
        out = {"mesh": d + "/m.####.obj", "report": d + "/report.json"}
    j = {"kind": "planar", "image": image, "method": "mls", "variant": variant, "density": step,
         "controls": p.tolist(), "keys": [{"frame": 1, "controls": q.tolist()}], "output": out}
    with open(d + "/job.json", "w") as f:
        json.dump(j, f)
    return d + "/job.json"


def deform_run(exe, threads, d, image, variant, p, q, step, k):
    path = job(d, image, variant, p, q, step, False)
    t = time.time()
    subprocess.run([exe, "-q", "--threads", threads, "--cache", f"{d}/cache{k}", "run", path], check=True)
    wall = time.time() - t
    r = json.load(open(d + "/report.json"))
    return wall, (r["precompute"]["precompute_ms"] + r["frames"][0]["map_ms"]) / 1e3


def check(exe, d, image, variant, p, q, step):
    path = job(d, image, variant, p, q, step, True)
    subprocess.run([exe, "-q", "--cache", d + "/cache-check", "run", path], check=True)
    v = np.array([[float(t) for t in l.split()[1:3]] for l in open(d + "/m.0001.obj") if l.startswith("v ")])
    _, g = grid_points(step)
    return float(np.abs(v - mls(variant, p, q, g)).max())


def main():
    exe = sys.argv[1]
    threads = arg("--threads", "2")
    repeat = int(arg("--repeat", "3"))
    step = float(arg("--grid", "10"))
    variants = [v for v in sys.argv[2:] if v in ("affine", "similarity", "rigid")] or ["affine", "similarity", "rigid"]
    from skimage import io, transform
    p, q = controls()
    with tempfile.TemporaryDirectory() as d:
        src = transform.resize(io.imread(ASTRONAUT), (SIZE, SIZE), order=1)
        image = d + "/astronaut2000.png"
        io.imsave(image, (src * 255).astype("uint8"), check_contrast=False)
        _, g = grid_points(step)
        print(f"2000 x 2000, 64 controls, grid {step:g} px ({len(g)} points), deform --threads {threads}, "
              f"NumPy {np.__version__} (1 thread), medians of {repeat}")
        print("| variant | deform run (wall) | NumPy warp | ratio | MLS alone: deform / NumPy | ratio | max diff px |")
        print("|---|---|---|---|---|---|---|")
        for variant in variants:
            ours, ours_mls, theirs, theirs_mls = [], [], [], []
            for k in range(repeat):
                wall, part = deform_run(exe, threads, d, image, variant, p, q, step, k)
                ours.append(wall)
                ours_mls.append(part)
                t = time.time()
                _, t_mls = numpy_warp(variant, src, p, q, step)
                theirs.append(time.time() - t)
                theirs_mls.append(t_mls)  # the (inverse) MLS at the grid: the same work as deform's map
            diff = check(exe, d, image, variant, p, q, step)
            a, b = statistics.median(ours), statistics.median(theirs)
            c, e = statistics.median(ours_mls), statistics.median(theirs_mls)
            print(f"| {variant} | {a:.2f} s | {b:.2f} s | {b / a:.1f}x | {c * 1e3:.0f} / {e * 1e3:.0f} ms | "
                  f"{e / c:.1f}x | {diff:.1e} |")


if __name__ == "__main__":
    main()
