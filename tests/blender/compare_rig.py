"""Compare deform's frames of a rig with Blender's evaluated armature deformation (rig_frames.py).

    python3 compare_rig.py BLENDER.json DEFORM_REST.obj B=FRAME.obj [B=FRAME.obj ...] [--json OUT.json]
    python3 compare_rig.py BLENDER.json --match-at B B=FRAME.obj ... [--json OUT.json]

With --match-at B (for when deform's rest mesh is not at hand as a file) the fit and the matching use
the posed meshes of Blender frame B instead of the rest meshes: weaker, since an error of frame B that
is itself a similarity is absorbed by the fit, but the other frames still measure it.

B is a Blender frame of BLENDER.json, FRAME.obj deform's mesh of the job frame that samples the same
animation time. The two tools' coordinates differ by the importers' axis and unit conversions (Blender
is Z up, glTF Y up, FBX in centimetres or metres), and their vertex lists differ (assimp splits
vertices at seams; Blender's FBX importer merges them), so:
 1. a similarity (scale s, rotation R, translation t) maps deform's rest mesh onto Blender's: started
    from each of the 24 axis-aligned rotations with the bounding boxes' scale and centres, the best by
    nearest-neighbour distance (ties, as on a symmetric rest mesh, broken by the frames), then refined
    by the least-squares similarity of the matched pairs (Umeyama 1991);
 2. each deform vertex is matched to Blender's vertex nearest to it at rest;
 3. per frame, error = max over deform's vertices of |s R x + t - y_match| / the diagonal of Blender's
    rest bounding box.
Prints one line per frame and `MAX_ERROR e`; with --json writes {"rest_error", "frames": {B: e},
"max_error", "scale", "rotation", "translation", "matched": n}. Exit 0 (the caller judges), 2 on bad usage.
"""
import itertools
import json
import sys

import numpy as np


def read_obj_vertices(path):
    with open(path) as f:
        return np.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")])


def nearest(a, b):
    """For each row of a, the index of the nearest row of b and its distance (brute force, chunked)."""
    idx = np.empty(len(a), dtype=np.int64)
    dist = np.empty(len(a))
    bb = (b * b).sum(1)
    for i in range(0, len(a), 2048):
        c = a[i:i + 2048]
        d2 = (c * c).sum(1)[:, None] - 2 * c @ b.T + bb[None, :]
        j = d2.argmin(1)
        idx[i:i + 2048] = j
        dist[i:i + 2048] = np.sqrt(np.maximum(d2[np.arange(len(c)), j], 0))
    return idx, dist


def axis_rotations():
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            r = np.zeros((3, 3))
            for row, (col, sg) in enumerate(zip(perm, signs)):
                r[row, col] = sg
            if np.linalg.det(r) > 0:
                yield r


def umeyama(a, b):
    """The similarity s, R, t minimising sum |s R a_i + t - b_i|^2."""
    ma, mb = a.mean(0), b.mean(0)
    ca, cb = a - ma, b - mb
    u, d, vt = np.linalg.svd(cb.T @ ca / len(a))
    e = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        e[2, 2] = -1
    r = u @ e @ vt
    s = np.trace(np.diag(d) @ e) / (ca * ca).sum(1).mean()
    return s, r, mb - s * r @ ma


def fit(rest_d, rest_b, posed):
    box = lambda p: (p.min(0), p.max(0))
    (lo_d, hi_d), (lo_b, hi_b) = box(rest_d), box(rest_b)
    s0 = np.linalg.norm(hi_b - lo_b) / np.linalg.norm(hi_d - lo_d)
    scored = []
    for r in axis_rotations():
        t = (lo_b + hi_b) / 2 - s0 * r @ ((lo_d + hi_d) / 2)
        _, dist = nearest(s0 * rest_d @ r.T + t, rest_b)
        scored.append((dist.mean(), r, t))
    best = min(c[0] for c in scored)
    diag = np.linalg.norm(hi_b - lo_b)
    ties = [c for c in scored if c[0] <= best + 1e-6 * diag]
    if len(ties) > 1 and posed:  # a symmetric rest mesh cannot tell them apart: the frames decide
        def frame_score(c):
            idx, _ = nearest(s0 * rest_d @ c[1].T + c[2], rest_b)
            return max(np.abs(s0 * x @ c[1].T + c[2] - y[idx]).max() for x, y in posed)
        ties.sort(key=frame_score)
    _, r, t = ties[0]
    s = s0
    for _ in range(3):
        idx, _ = nearest(s * rest_d @ r.T + t, rest_b)
        s, r, t = umeyama(rest_d, rest_b[idx])
    mapped = s * rest_d @ r.T + t
    idx, _ = nearest(mapped, rest_b)
    return s, r, t, idx, float(np.linalg.norm(mapped - rest_b[idx], axis=1).max() / diag), diag


def main(argv):
    args = list(argv)
    out = match_at = None
    if "--json" in args:
        out = args[args.index("--json") + 1]
        args.remove("--json")
        args.remove(out)
    if "--match-at" in args:
        match_at = args[args.index("--match-at") + 1]
        args.remove("--match-at")
        args.remove(match_at)
        args.insert(1, None)
    if len(args) < 3:
        print(__doc__)
        return 2
    with open(args[0]) as f:
        blender = json.load(f)
    rest_d = read_obj_vertices(args[1]) if args[1] else None
    rest_b = np.array(blender["rest"])
    by_frame = {fr["blender_frame"]: np.array(fr["positions"]) for fr in blender["frames"]}
    pairs = []
    for a in args[2:]:
        b, path = a.split("=", 1)
        if int(b) not in by_frame:
            print(f"compare_rig: Blender frame {b} is not in {args[0]} (it has {sorted(by_frame)})")
            return 2
        pairs.append((int(b), read_obj_vertices(path)))
    if match_at is not None:
        found = [x for b, x in pairs if b == int(match_at)]
        if not found:
            print(f"compare_rig: --match-at {match_at} is not one of the frames given")
            return 2
        rest_d, rest_b = found[0], by_frame[int(match_at)]
    s, r, t, idx, rest_err, diag = fit(rest_d, rest_b, [(x, by_frame[b]) for b, x in pairs if len(x) == len(rest_d)])
    result = {"rest_error": rest_err, "frames": {}, "scale": s, "rotation": r.tolist(), "translation": t.tolist(),
              "matched": int(len(idx))}
    print(f"similarity: scale {s:.9g}; rest meshes after it: max {rest_err:.3g} of the bbox diagonal")
    for b, x in pairs:
        if len(x) != len(rest_d):
            print(f"compare_rig: frame {b}: {len(x)} vertices, deform's rest {len(rest_d)}")
            return 2
        e = float(np.linalg.norm(s * x @ r.T + t - by_frame[b][idx], axis=1).max() / diag)
        result["frames"][str(b)] = e
        print(f"Blender frame {b}: max error {e:.3g} of the bbox diagonal")
    result["max_error"] = max(result["frames"].values(), default=0.0)
    print(f"MAX_ERROR {result['max_error']:.6g}")
    if out:
        with open(out, "w") as f:
            json.dump(result, f)
    return 0


sys.exit(main(sys.argv[1:]))
