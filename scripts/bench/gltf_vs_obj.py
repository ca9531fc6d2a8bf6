#!/usr/bin/python3
"""Writing a sequence as one .glb versus the OBJ sequence (issue 16), in the same run.

Runs configs/human-poisson.json (394 frames, 18,453 vertices) with output.mesh (OBJ with normals, the
default) and output.gltf, and reads from the run's report, for the same frames in the same process:
  obj   the sum over frames of write_ms (each frame's vertex normals, OBJ formatting, atomic write)
  glb   precompute.gltf.write_ms (normals of every frame, morph-target deltas, JSON + binary chunk,
        one atomic write), after the frames
Target: glb under 0.5x obj. One thread (--threads 1), so that the per-frame OBJ times are not those of
two frames sharing the machine. Prints one markdown row: medians of --repeat runs (default 3), sizes.
Usage: scripts/bench/gltf_vs_obj.py build/deform [--repeat N] [--work DIR]
"""
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__)
        return 2
    deform = os.path.abspath(argv[0])
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    work = argv[argv.index("--work") + 1] if "--work" in argv else tempfile.mkdtemp(prefix="bench-gltf-")
    os.makedirs(work, exist_ok=True)
    src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "configs")
    with open(os.path.join(src, "human-poisson.json")) as f:
        job = json.load(f)
    for k in ("rest", "skeleton", "handles"):
        job[k] = os.path.normpath(os.path.join(src, job[k]))
    job["poses"]["dmat"] = os.path.normpath(os.path.join(src, job["poses"]["dmat"]))
    obj, glb, sizes = [], [], None
    for i in range(repeat):
        out = os.path.join(work, f"run{i}")
        shutil.rmtree(out, ignore_errors=True)
        job["output"] = {"mesh": os.path.join(out, "human.####.obj"), "gltf": os.path.join(out, "human.glb"),
                         "report": os.path.join(out, "report.json")}
        job["cache"] = os.path.join(work, "cache")
        path = os.path.join(work, "job.json")
        with open(path, "w") as f:
            json.dump(job, f)
        subprocess.run([deform, "-q", "--threads", "1", "run", path], check=True)
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)
        obj.append(sum(fr["write_ms"] for fr in rep["frames"]))
        glb.append(rep["precompute"]["gltf"]["write_ms"])
        objs = [os.path.join(out, n) for n in os.listdir(out) if n.endswith(".obj")]
        sizes = (sum(os.path.getsize(p) for p in objs), os.path.getsize(os.path.join(out, "human.glb")), len(objs))
        if i + 1 < repeat:
            shutil.rmtree(out)
    o, g = statistics.median(obj), statistics.median(glb)
    print(f"| 394-frame human: one .glb vs the OBJ sequence, same run, 1 thread | glb {g:.0f} ms vs OBJ {o:.0f} ms "
          f"(sum of {sizes[2]} frames' write_ms) = **{g / o:.2f}x**; files {sizes[1] / 1e6:.0f} MB vs "
          f"{sizes[0] / 1e6:.0f} MB | `python3 scripts/bench/gltf_vs_obj.py build/deform --repeat {repeat}` |")
    return 0


sys.exit(main(sys.argv[1:]))
