"""Blender side of scripts/bench/rig_vs_blender.py: Blender's own per-frame evaluation of a rig's
armature deformation, timed inside Blender (no process start, no import).

    blender -b --factory-startup --python blender_rig_eval.py -- RIG OUT.json [COUNT]

Imports RIG as tests/blender/rig_frames.py does (FBX with anim_offset 0; glTF), then for COUNT frames
spread evenly over the action's frame range (default: every integer frame of it) times, per frame:
  set_ms:  scene.frame_set(b): the animation curves, the pose, and the depsgraph update that runs
           the armature modifiers of the skinned meshes (Blender evaluates them on frame change);
  mesh_ms: evaluated_get + to_mesh + foreach_get of the vertex coordinates into a numpy array (the
           deformed positions in memory, the counterpart of deform's positions after a solve).
Writes {"file", "vertices", "frames", "set_ms": [...], "mesh_ms": [...]}.
"""
import json
import sys
import time

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer calls numpy.bool, gone in numpy 1.24

import bpy  # noqa: E402


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    path, out = args[0], args[1]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    if path.lower().endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path, anim_offset=0.0)
    else:
        bpy.ops.import_scene.gltf(filepath=path)
    scene = bpy.context.scene
    objs = [o for o in scene.objects if o.type == "MESH" and any(m.type == "ARMATURE" and m.object for m in o.modifiers)]
    arm = [o for o in scene.objects if o.type == "ARMATURE" and o.animation_data and o.animation_data.action]
    if not objs or not arm:
        sys.exit("blender_rig_eval: no skinned mesh or no animated armature in " + path)
    b0, b1 = (float(x) for x in arm[0].animation_data.action.frame_range)
    count = int(args[2]) if len(args) > 2 else int(b1 - b0) + 1
    frames = [int(round(b0 + (b1 - b0) * i / max(count - 1, 1))) for i in range(count)]
    scene.frame_set(frames[-1])  # warm: first evaluation allocates
    result = {"file": path, "vertices": sum(len(o.data.vertices) for o in objs), "frames": frames, "set_ms": [], "mesh_ms": []}
    for b in frames:
        t0 = time.perf_counter()
        scene.frame_set(b)
        t1 = time.perf_counter()
        dg = bpy.context.evaluated_depsgraph_get()
        for o in objs:
            e = o.evaluated_get(dg)
            me = e.to_mesh()
            co = numpy.empty(3 * len(me.vertices), dtype=numpy.float32)
            me.vertices.foreach_get("co", co)
            e.to_mesh_clear()
        t2 = time.perf_counter()
        result["set_ms"].append(1000 * (t1 - t0))
        result["mesh_ms"].append(1000 * (t2 - t1))
    with open(out, "w") as fh:
        json.dump(result, fh)


main()
