#!/usr/bin/python3
"""Thesis Figure 4.9 side by side: the sinusoidal bar mapped to a triangle by the conformal map (angle
prescription), harmonic coordinates and Cauchy-Green, on the same cage and target (configs/
bar-triangle-*.json). Runs deform on each config into a scratch folder and prints, for the last frame:
the largest deviation of the mapped boundary's direction from the target cage's edge direction (chords
between consecutive mapped boundary vertices of the mesh, middle 90% of every cage edge, the edges
into the bar's two flattened corners listed apart), folds, |f'| range and the conformal distortion
the report gives.

  python3 scripts/bench/bar_triangle_compare.py build/deform
"""
import cmath
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIGS = os.path.join(HERE, "..", "..", "configs")
FLATTENED = {33, 0, 15, 16}  # edges into the bar corners the triangle flattens (f' vanishes there)


def obj_points(path):
    pts = []
    with open(path) as f:
        for line in f:
            s = line.split()
            if s and s[0] == "v":
                pts.append(complex(float(s[1]), float(s[2])))
    return pts


def straightness(source, mapped, cage, target):
    """Per cage edge, the largest angle (degrees) between a chord of consecutive mapped boundary
    vertices and the target edge, over the middle 90% of the edge."""
    n = len(cage)
    out = []
    for e in range(n):
        a, b = cage[e], cage[(e + 1) % n]
        on = []
        for i, z in enumerate(source):
            t = ((z - a) / (b - a)).real
            if -1e-9 <= t <= 1 + 1e-9 and abs(z - (a + t * (b - a))) < 1e-3:
                on.append((t, i))
        on.sort()
        want = target[(e + 1) % n] - target[e]
        worst = 0.0
        for (t0, i0), (t1, i1) in zip(on, on[1:]):
            if t0 < 0.05 or t1 > 0.95:
                continue
            d = mapped[i1] - mapped[i0]
            worst = max(worst, abs(math.degrees(cmath.phase(d / want))))
        out.append(worst)
    return out


def main():
    deform = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/deform")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for method in ["conformal", "harmonic", "cauchy-green"]:
            job = json.load(open(os.path.join(CONFIGS, f"bar-triangle-{method}.json")))
            out = os.path.join(tmp, method)
            job["output"] = {"mesh": os.path.join(out, "f.####.obj"), "report": os.path.join(out, "report.json")}
            path = os.path.join(tmp, method + ".json")
            json.dump(job, open(path, "w"))
            subprocess.run([deform, "--cache", os.path.join(tmp, "cache"), "-q", "run", path], check=True)
            report = json.load(open(os.path.join(out, "report.json")))
            last = report["frames"][-1]
            cage = [complex(*p) for p in job["cage"]["points"]]
            target = [complex(*p) for p in job["keys"][-1]["cage"]]
            src = obj_points(os.path.join(out, "f.0001.obj"))
            dst = obj_points(os.path.join(out, "f.%04d.obj" % last["frame"]))
            dev = straightness(src, dst, cage, target)
            q = last["quality"]
            rows.append((method, max(d for e, d in enumerate(dev) if e not in FLATTENED),
                         max(dev[e] for e in FLATTENED), q.get("folds"), q.get("min_abs_derivative"),
                         q.get("conformal_distortion_mean"), q.get("conformal_distortion_max"),
                         report["precompute"]["precompute_ms"]))
    print("| method | edge direction, max deg (30 edges) | edges into flattened corners | folds | min abs f' |"
          " conformal distortion mean / max | precompute ms |")
    print("|---|---|---|---|---|---|---|")
    for m, a, b, folds, md, cm, cx, ms in rows:
        mds = "n/a (not holomorphic)" if md is None else "%.3g" % md
        print(f"| {m} | {a:.2f} | {b:.1f} | {folds} | {mds} | {cm:.3g} / {cx:.3g} | {ms:.0f} |")


if __name__ == "__main__":
    main()
