#!/usr/bin/python3
"""The wave strip of thesis Figure 2.6, with its analytic answer.

A flat strip (length 10 along x, width 3 along y) carrying sinusoidal waves z = a sin(2 pi k x / 10),
about 24,000 triangles, rigged with a chain of 8 bones along its centre line (band handles at each bone's
middle). The strip bent uniformly by an angle B about the y axis (curling towards +z) is known in closed
form: arc length x goes to angle B x / 10 on a circle of radius 10 / B, and the waves become radial
offsets, undistorted. The generator writes, into OUT (default out/data/wave-strip):
  rest.obj, skeleton.tgf, handles.dmat      the rig
  bend180.obj                               the example: the strip bent by 180 degrees (analytic)
  truth180.obj, truth360.obj                the analytic answers at 180 and 360 degrees (a closed cylinder)
  pose180.json, pose360.json                the chain's relative rotation vectors (degrees) for those bends
Bone b's relative rotation is B/8 about -y (the root bone B/16), so the bones are chords of the analytic
circle. Plain Python (no numpy) so that it runs on a bare Debian.

  python3 data-gen/wave_strip.py [OUT]
"""
import json
import math
import os
import sys

LENGTH, WIDTH, AMPLITUDE, WAVES = 10.0, 3.0, 0.06, 12
NX, NY, BONES = 200, 60, 8  # 2 * 200 * 60 = 24,000 triangles


def rest_vertices():
    V = []
    for j in range(NY + 1):
        for i in range(NX + 1):
            x = LENGTH * i / NX
            V.append((x, WIDTH * j / NY, AMPLITUDE * math.sin(2 * math.pi * WAVES * x / LENGTH)))
    return V


def faces():
    F = []
    for j in range(NY):
        for i in range(NX):
            a = j * (NX + 1) + i
            b, c = a + 1, a + NX + 1
            F.append((a, b, c + 1))
            F.append((a, c + 1, c))
    return F


def bent(V, angle):
    """The analytic bend by `angle` radians: x -> angle x / LENGTH on a circle of radius LENGTH / angle
    centred above the start, the wave height z along the inward normal."""
    if angle == 0:
        return list(V)
    R = LENGTH / angle
    out = []
    for x, y, z in V:
        t = x / R
        out.append(((R - z) * math.sin(t), y, R - (R - z) * math.cos(t)))
    return out


def write_obj(path, V, F):
    with open(path, "w") as f:
        for v in V:
            f.write("v %.17g %.17g %.17g\n" % v)
        for a, b, c in F:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def pose(degrees):
    """Relative rotation vectors (degrees) of the chain for a uniform bend: chords of the circle."""
    step = degrees / BONES
    return [[0.0, -(step / 2 if b == 0 else step), 0.0] for b in range(BONES)]


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "out", "data", "wave-strip")
    os.makedirs(out, exist_ok=True)
    V, F = rest_vertices(), faces()
    write_obj(os.path.join(out, "rest.obj"), V, F)
    with open(os.path.join(out, "skeleton.tgf"), "w") as f:
        for j in range(BONES + 1):
            f.write("%d %.17g %.17g 0\n" % (j + 1, LENGTH * j / BONES, WIDTH / 2))
        f.write("#\n")
        for b in range(BONES):
            f.write("%d %d\n" % (b + 1, b + 2))
    seg = LENGTH / BONES
    handles = []
    for x, _, _ in V:
        b = min(int(x / seg), BONES - 1)
        handles.append(b if abs(x - (b + 0.5) * seg) < 0.15 * seg else -1)
    with open(os.path.join(out, "handles.dmat"), "w") as f:
        f.write("1 %d\n" % len(handles))
        f.write("".join("%d\n" % h for h in handles))
    write_obj(os.path.join(out, "bend180.obj"), bent(V, math.pi), F)
    for deg in (180, 360):
        write_obj(os.path.join(out, "truth%d.obj" % deg), bent(V, math.radians(deg)), F)
        with open(os.path.join(out, "pose%d.json" % deg), "w") as f:
            json.dump(pose(deg), f)


if __name__ == "__main__":
    main()
