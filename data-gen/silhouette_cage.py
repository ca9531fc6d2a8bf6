#!/usr/bin/python3
"""Cage around an image silhouette, with keyframe target cages that bend a part of it.

Writes a deform planar job (JSON) to stdout. The cage is the outer contour of the dilated silhouette
(dark pixels, or opaque pixels with --alpha), simplified to a polygon (Douglas-Peucker) and checked
to be simple. Each --bend rotates the cage vertices inside a box about a hinge point, so the target
cage bends a limb, neck or tail: the case the thesis deforms in Figures 3.2-3.4.

Example (the configs/horse-*.json jobs):
  data-gen/silhouette_cage.py /usr/lib/python3/dist-packages/skimage/data/horse.png \
      --method cauchy-green --bend 250,0,400,160,285,140,-30 --frames 24 --out ../out/horse-cg/horse.####.exr
Needs Debian's python3-skimage (and numpy, scipy).
"""
import argparse
import json
import math
import sys

import numpy as np
from scipy import ndimage
from skimage import io, measure


def segments_cross(p1, p2, p3, p4):
    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    d1, d2 = orient(p3, p4, p1), orient(p3, p4, p2)
    d3, d4 = orient(p1, p2, p3), orient(p1, p2, p4)
    return d1 * d2 < 0 and d3 * d4 < 0


def is_simple(poly):
    n = len(poly)
    for i in range(n):
        for j in range(i + 1, n):
            if abs(i - j) <= 1 or (i == 0 and j == n - 1):
                continue
            if segments_cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]):
                return False
    return True


def silhouette_cage(path, alpha, dilate, tolerance):
    img = io.imread(path)
    if alpha:
        mask = img[..., 3] > 127
    else:
        grey = img[..., :3].mean(axis=-1) if img.ndim == 3 else img
        mask = grey < 128
        if img.ndim == 3 and img.shape[2] == 4:
            mask &= img[..., 3] > 0
    mask = ndimage.binary_fill_holes(mask)
    labels, count = ndimage.label(mask)
    if count == 0:
        sys.exit(f"{path}: no silhouette found")
    sizes = ndimage.sum(mask, labels, range(1, count + 1))
    mask = labels == (1 + int(np.argmax(sizes)))
    inner = ndimage.distance_transform_edt(mask) > 3  # control points keep 3 px inside the silhouette
    mask = ndimage.binary_dilation(mask, iterations=dilate)
    padded = np.pad(mask, 1)
    contour = max(measure.find_contours(padded.astype(float), 0.5), key=len) - 1.0
    poly = measure.approximate_polygon(contour, tolerance)[:-1]  # closed: drop the repeated point
    pts = [[round(float(c), 2), round(float(r), 2)] for r, c in poly]  # (row, col) -> (x, y)
    # counter-clockwise in the y-down pixel plane means positive shoelace area in (x, y)
    area = sum(pts[i][0] * pts[(i + 1) % len(pts)][1] - pts[(i + 1) % len(pts)][0] * pts[i][1] for i in range(len(pts)))
    if area < 0:
        pts.reverse()
    if not is_simple(pts):
        sys.exit(f"{path}: simplified contour self-intersects; lower --tolerance")
    return pts, img.shape[1], img.shape[0], inner


def spread_points(inner, count):
    """Farthest-point sampling of `count` pixels deep inside the silhouette (control points)."""
    ys, xs = np.nonzero(inner)
    cand = np.stack([xs + 0.5, ys + 0.5], axis=1)
    chosen = [cand[np.argmin(cand[:, 0])]]  # start at the leftmost (tail) to be deterministic
    dist = np.linalg.norm(cand - chosen[0], axis=1)
    for _ in range(count - 1):
        i = int(np.argmax(dist))
        chosen.append(cand[i])
        dist = np.minimum(dist, np.linalg.norm(cand - cand[i], axis=1))
    return [[round(float(x), 2), round(float(y), 2)] for x, y in chosen]


def bend(pts, spec):
    x0, y0, x1, y1, cx, cy, deg = spec
    a = math.radians(deg)
    out = []
    for x, y in pts:
        if x0 <= x <= x1 and y0 <= y <= y1:
            dx, dy = x - cx, y - cy
            x, y = cx + dx * math.cos(a) - dy * math.sin(a), cy + dx * math.sin(a) + dy * math.cos(a)
        out.append([round(x, 3), round(y, 3)])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("image")
    ap.add_argument("--alpha", action="store_true", help="silhouette = opaque pixels (else dark pixels)")
    ap.add_argument("--dilate", type=int, default=6, help="pixels between silhouette and cage")
    ap.add_argument("--tolerance", type=float, default=4.0, help="polygon simplification in pixels")
    ap.add_argument("--method", default="cauchy-green")
    ap.add_argument("--bend", action="append", default=[], help="x0,y0,x1,y1,cx,cy,degrees")
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--controls", type=int, default=0, help="p2p/mls: number of control points spread over the silhouette")
    ap.add_argument("--image-path", help="image path to write into the job (default: as given)")
    ap.add_argument("--out", required=True, help="output image pattern")
    ap.add_argument("--mesh-out")
    ap.add_argument("--report")
    args = ap.parse_args()
    pts, w, h, inner = silhouette_cage(args.image, args.alpha, args.dilate, args.tolerance)
    target = pts
    for b in args.bend:
        target = bend(target, [float(v) for v in b.split(",")])
    job = {"kind": "planar", "description": f"generated by data-gen/silhouette_cage.py from {args.image}",
           "image": args.image_path or args.image, "method": args.method, "cage": {"points": pts}}
    if args.controls:
        # Control points spread over the silhouette; their targets follow the same bends as the cage.
        job["controls"] = spread_points(inner, args.controls)
        moved = job["controls"]
        for b in args.bend:
            moved = bend(moved, [float(v) for v in b.split(",")])
        job["keys"] = [{"frame": 1, "controls": job["controls"]}, {"frame": args.frames, "controls": moved}]
    else:
        job["keys"] = [{"frame": 1, "cage": pts}, {"frame": args.frames, "cage": target}]
    job["output"] = {"image": args.out}
    if args.mesh_out:
        job["output"]["mesh"] = args.mesh_out
    if args.report:
        job["output"]["report"] = args.report
    json.dump(job, sys.stdout, indent=None, separators=(", ", ": "))
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
