#!/usr/bin/python3
"""A bending arm with a muscle bulge that grows with the elbow angle, and its ground truth.

A closed tube along x (upper arm 0..1, forearm 1..2, radius 0.12, 100 rings of 48 vertices, ~9,700
triangles) on two bones meeting at the elbow (1, 0, 0), band handles at the ends. The arm at elbow angle
A (forearm turned towards +z, about -y) is known in closed form: the centre line bends uniformly over a
zone of length 0.4 around the elbow (tangent angle rising linearly from 0 to A), cross-sections stay
perpendicular to it, and a biceps on the upper arm's +z side (centre x = 0.6, width 0.15) pushes the
surface out radially by h(A) * exp(-((x - 0.6) / 0.15)^2) * max(0, sin phi)^2 with h(A) = 0.25 * radius *
A / 90 degrees (linear in the angle). Writes into OUT (default out/data/bending-arm):
  rest.obj, skeleton.tgf, handles.dmat
  example045.obj, example090.obj      the examples at 45 and 90 degrees
  truth045.obj ... truth135.obj       ground truth at 45, 90, 120, 135 degrees (120 and 135 lie beyond
                                      the examples)
Plain Python (no numpy).

  python3 data-gen/bending_arm.py [OUT]
"""
import math
import os
import sys

L1, L2, RADIUS, RINGS, AROUND = 1.0, 1.0, 0.12, 100, 48
ZONE, BICEPS_X, BICEPS_W = 0.4, 0.6, 0.15
ANGLES = (45, 90, 120, 135)


def rest():
    V = []
    for k in range(RINGS + 1):
        x = (L1 + L2) * k / RINGS
        for i in range(AROUND):
            t = 2 * math.pi * i / AROUND
            V.append((x, RADIUS * math.cos(t), RADIUS * math.sin(t)))
    V.append((0.0, 0.0, 0.0))
    V.append((L1 + L2, 0.0, 0.0))
    F = []
    n = AROUND * (RINGS + 1)
    for k in range(RINGS):
        for i in range(AROUND):
            a, b = k * AROUND + i, k * AROUND + (i + 1) % AROUND
            c, d = a + AROUND, b + AROUND
            F.append((a, c, d))
            F.append((a, d, b))
    for i in range(AROUND):
        F.append((n, i, (i + 1) % AROUND))
        F.append((n + 1, RINGS * AROUND + (i + 1) % AROUND, RINGS * AROUND + i))
    return V, F


def centre(s, angle):
    """Centre-line point, tangent angle at arc length s for elbow angle `angle` (radians)."""
    s0, s1 = L1 - ZONE / 2, L1 + ZONE / 2
    if angle == 0 or s <= s0:
        return (s, 0.0), 0.0
    k = angle / ZONE
    if s <= s1:
        t = k * (s - s0)
        return (s0 + math.sin(t) / k, (1 - math.cos(t)) / k), t
    end = (s0 + math.sin(angle) / k, (1 - math.cos(angle)) / k)
    return (end[0] + (s - s1) * math.cos(angle), end[1] + (s - s1) * math.sin(angle)), angle


def posed(V, degrees):
    a = math.radians(degrees)
    h = 0.25 * RADIUS * degrees / 90.0
    out = []
    for x, y, z in V:
        rho = math.hypot(y, z)
        if rho > 0:
            phi = math.atan2(z, y)
            bump = h * math.exp(-((x - BICEPS_X) / BICEPS_W) ** 2) * max(0.0, math.sin(phi)) ** 2
            y, z = y * (1 + bump / rho), z * (1 + bump / rho)
        (cx, cz), t = centre(x, a)
        # cross-section axes: y stays y, z turns with the tangent to the normal (-sin t, cos t)
        out.append((cx - z * math.sin(t), y, cz + z * math.cos(t)))
    return out


def write_obj(path, V, F):
    with open(path, "w") as f:
        for v in V:
            f.write("v %.17g %.17g %.17g\n" % v)
        for a, b, c in F:
            f.write("f %d %d %d\n" % (a + 1, b + 1, c + 1))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "out", "data", "bending-arm")
    os.makedirs(out, exist_ok=True)
    V, F = rest()
    write_obj(os.path.join(out, "rest.obj"), V, F)
    with open(os.path.join(out, "skeleton.tgf"), "w") as f:
        f.write("1 0 0 0\n2 %.17g 0 0\n3 %.17g 0 0\n#\n1 2\n2 3\n" % (L1, L1 + L2))
    with open(os.path.join(out, "handles.dmat"), "w") as f:
        f.write("1 %d\n" % len(V))
        f.write("".join("%d\n" % (0 if x < 0.5 else 1 if x > L1 + L2 - 0.5 else -1) for x, _, _ in V))
    for deg in ANGLES:
        P = posed(V, deg)
        write_obj(os.path.join(out, "truth%03d.obj" % deg), P, F)
        if deg in (45, 90):
            write_obj(os.path.join(out, "example%03d.obj" % deg), P, F)


if __name__ == "__main__":
    main()
