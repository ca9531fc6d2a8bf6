#!/usr/bin/env python3
"""Rig jobs per frame (issue 16): asset weights vs harmonic weights at the same mesh, and deform vs
Blender's own armature evaluation of the same asset, side by side in one run.

    python3 scripts/bench/rig_vs_blender.py DEFORM [--repeat 5] [--work DIR] [--blender blender]

Jobs (written into DIR): each asset of Debian's assimp-testmodels below x method lbs, poisson x
weights asset, harmonic, all frames of the file's first animation (FBX at its own rate, others 24 fps).
Figures compared (like with like: a pose from the animation turned into deformed positions in memory):
  deform:  the report's per-frame `solve_ms` (wall) and `solve_thread_cpu_ms`: sampling the
           animation at the frame, forward kinematics, and the method's solve, up to the #V x 3
           positions; NOT the OBJ write (`write_ms`), not the process start, import or precompute.
  Blender: scripts/bench/blender_rig_eval.py inside Blender 3.4: frame_set (curves, pose, depsgraph
           with the armature modifiers) + evaluated_get + to_mesh + foreach_get of the coordinates;
           not Blender's start or import.
Each repetition runs every deform job and every Blender evaluation once, interleaved (the machine is
shared and noisy); a figure is the median over frames within a repetition, then the median over
repetitions; ratios are formed per repetition, then their median is printed with the min-max range.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

MODELS = "/usr/share/assimp/models/"
DEFORM_ASSETS = ["FBX/animation_with_skeleton.fbx", "FBX/huesitos.fbx", "glTF2/simple_skin/simple_skin.gltf", "X/BCN_Epileptic.X"]
BLENDER_ASSETS = ["FBX/animation_with_skeleton.fbx", "FBX/huesitos.fbx", "glTF2/simple_skin/simple_skin.gltf"]
# harmonic: the rig job's own handles (configs/README.md "Rig jobs": each vertex's largest asset
# weight, where it is within 0.9 of that bone's peak); harmonic-argmax: handles at every vertex whose
# largest asset weight is >= 0.5 (that bone), a second, denser handle set beside it.
WEIGHTS = ("asset", "harmonic", "harmonic-argmax")
HERE = os.path.dirname(os.path.abspath(__file__))


def job_file(work, asset, method, weights, handles=None):
    name = f"{os.path.basename(asset).split('.')[0]}-{method}-{weights}"
    out = os.path.join(work, name)
    job = {"kind": "skeletal", "rig": MODELS + asset, "weights": weights.split("-")[0], "method": method,
           "output": {"mesh": out + "/m.####.obj", "report": out + "/report.json"}}
    if handles:
        job["handles"] = handles
    if not asset.lower().endswith(".fbx"):
        job["fps"] = 24
    path = os.path.join(work, name + ".json")
    with open(path, "w") as fh:
        json.dump(job, fh)
    return name, path, out + "/report.json"


def argmax_handles(deform, work, asset):
    """A handles DMAT giving each vertex its largest asset weight's bone where that weight is >= 0.5
    (else free), from `deform export weights` of the asset-weight lbs job; None if that fails."""
    _, job, _ = job_file(work, asset, "lbs", "asset")
    w = os.path.join(work, os.path.basename(asset) + ".weights.dmat")
    if subprocess.run([deform, "export", "weights", job, "-o", w], capture_output=True).returncode != 0:
        return None
    with open(w) as fh:
        tok = fh.read().split()
    cols, rows = int(tok[0]), int(tok[1])
    vals = [float(x) for x in tok[2:]]  # column-major
    out = os.path.join(work, os.path.basename(asset) + ".handles.dmat")
    with open(out, "w") as fh:
        fh.write(f"1 {rows}\n")
        for v in range(rows):
            col = [vals[b * rows + v] for b in range(cols)]
            b = max(range(cols), key=lambda k: col[k])
            fh.write(f"{b if col[b] >= 0.5 else -1}\n")
    return out


def run_deform(deform, path, report):
    r = subprocess.run([deform, "run", path], capture_output=True, text=True)
    if r.returncode != 0:
        return None, (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
    with open(report) as fh:
        rep = json.load(fh)
    frames, pre = rep["frames"], rep["precompute"]
    return (statistics.median(f["solve_ms"] for f in frames), statistics.median(f["solve_thread_cpu_ms"] for f in frames),
            len(frames), len(pre.get("bones_without_handle", [])), pre.get("bones")), None


def run_blender(blender, asset, work):
    out = os.path.join(work, "blender-" + os.path.basename(asset) + ".json")
    # A pyenv / venv python on PATH (this script's own) would hide the system numpy from Blender's python.
    env = dict(os.environ, PATH=":".join(p for p in os.environ.get("PATH", "").split(":") if ".pyenv" not in p and "venv" not in p))
    r = subprocess.run([blender, "-b", "--factory-startup", "--python", os.path.join(HERE, "blender_rig_eval.py"), "--",
                        MODELS + asset, out], capture_output=True, text=True, env=env)
    if r.returncode != 0 or not os.path.exists(out):
        return None
    with open(out) as fh:
        b = json.load(fh)
    total = [s + m for s, m in zip(b["set_ms"], b["mesh_ms"])]
    return statistics.median(total), statistics.median(b["set_ms"]), len(total), b["vertices"]


def spread(xs):
    return f"{statistics.median(xs):.3f} ({min(xs):.3f}-{max(xs):.3f})"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("deform")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--work", default=None)
    ap.add_argument("--blender", default="blender")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="bench-rig-")
    os.makedirs(work, exist_ok=True)
    deform = os.path.abspath(a.deform)
    assets = [x for x in DEFORM_ASSETS if os.path.exists(MODELS + x)]
    handles = {x: argmax_handles(deform, work, x) for x in assets}
    jobs = [(asset, m, w) + job_file(work, asset, m, w, handles[asset] if w == "harmonic-argmax" else None)
            for asset in assets for m in ("lbs", "poisson") for w in WEIGHTS if w != "harmonic-argmax" or handles[asset]]
    runs = {j[3]: [] for j in jobs}
    errors = {}
    blender = {asset: [] for asset in BLENDER_ASSETS if os.path.exists(MODELS + asset)}
    for rep in range(a.repeat):
        for asset, m, w, name, path, report in jobs:
            res, err = run_deform(deform, path, report)
            if res:
                runs[name].append(res)
            else:
                errors[name] = err
        for asset in blender:
            res = run_blender(a.blender, asset, work)
            if res:
                blender[asset].append(res)
        print(f"repetition {rep + 1}/{a.repeat} done (load {os.getloadavg()[0]:.1f})", file=sys.stderr)
    print(f"load average at the end: {os.getloadavg()[0]:.1f}; work folder {work}")
    print("\n## per frame, asset weights vs harmonic weights (median of repetitions; ms)")
    print("| asset | method | harmonic handles | bones without handle | frames | asset solve_ms | harmonic solve_ms | asset / harmonic (wall) | by thread CPU |")
    print("|---|---|---|---|---|---|---|---|---|")
    for asset in assets:
        for m in ("lbs", "poisson"):
            base = os.path.basename(asset).split(".")[0]
            for hw in WEIGHTS[1:]:
                ra, rh = runs.get(f"{base}-{m}-asset", []), runs.get(f"{base}-{m}-{hw}", [])
                label = "largest, >= 0.9 of its peak (default)" if hw == "harmonic" else "largest asset weight >= 0.5"
                if not ra or not rh:
                    err = errors.get(f"{base}-{m}-asset") or errors.get(f"{base}-{m}-{hw}", "not run")
                    print(f"| {base} | {m} | {label} | - | - | failed: {err} | | | |")
                    continue
                n = min(len(ra), len(rh))
                wall = [ra[i][0] / rh[i][0] for i in range(n)]
                cpu = [ra[i][1] / rh[i][1] for i in range(n)]
                print(f"| {base} | {m} | {label} | {rh[0][3]} of {rh[0][4]} | {ra[0][2]} | {spread([r[0] for r in ra])} | "
                      f"{spread([r[0] for r in rh])} | {spread(wall)} | {spread(cpu)} |")
    print("\n## per frame, deform (asset weights) vs Blender's evaluation (median of repetitions; ms)")
    print("| asset | vertices | Blender frame_set + to_mesh | of it frame_set | method | deform solve_ms | deform / Blender |")
    print("|---|---|---|---|---|---|---|")
    for asset, bl in blender.items():
        base = os.path.basename(asset).split(".")[0]
        if not bl:
            print(f"| {base} | - | Blender failed | | | | |")
            continue
        for m in ("lbs", "poisson"):
            rd = runs.get(f"{base}-{m}-asset", [])
            n = min(len(rd), len(bl))
            ratio = [rd[i][0] / bl[i][0] for i in range(n)]
            print(f"| {base} | {bl[0][3]} | {spread([b[0] for b in bl])} | {spread([b[1] for b in bl])} | {m} | "
                  f"{spread([r[0] for r in rd]) if rd else errors.get(base + '-' + m + '-asset')} | {spread(ratio) if ratio else '-'} |")


if __name__ == "__main__":
    main()
