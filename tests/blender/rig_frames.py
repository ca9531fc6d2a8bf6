"""Blender side of tests/blender: a rig's armature deformation evaluated by Blender (the oracle of lbs
with the asset's weights).

    blender -b --factory-startup --python rig_frames.py -- RIG OUT.json [COUNT [keys]]

Imports RIG (.fbx, .gltf, .glb; the FBX importer with anim_offset 0, so that animation time 0 is
Blender frame 0 as with glTF), takes the first animated armature's action frame range [b0, b1], and
evaluates every skinned mesh (through the depsgraph: armature modifiers, in world coordinates) at COUNT
(default 6) frames spread evenly over it, b0 and b1 included; with `keys`, COUNT frames spread evenly
over the action's keyframes instead. glTF needs that: Blender's importer turns a LINEAR rotation
sampler into per-component linear quaternion curves (normalised lerp), where glTF specifies slerp, so
between keys Blender and deform (which slerps, as the specification and three.js do) differ by
design (4e-4 of the diagonal on simple_skin.gltf); at the keys both are the file's values. Dumps
  {"file", "fps": the scene's frames per second, "frame_range": [b0, b1], "meshes": [names, in order],
   "counts": [vertices per mesh], "rest": [[x, y, z], ...] (the meshes' undeformed vertices in world
   coordinates, concatenated), "frames": [{"blender_frame": b, "time": b / fps, "positions": [...]}],
   "seconds_per_frame": [...], "mean_seconds_per_frame": ...}
Timing: time.perf_counter around frame_set + evaluated_get + to_mesh (+ reading the coordinates out)
of all skinned meshes, per frame, inside Blender; printed as BLENDER_EVAL_MS for docs/PERFORMANCE.md.
Coordinates are Blender's (Z up, the importer's unit scale): the comparison fits a similarity.
"""
import json
import sys
import time

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer calls numpy.bool, gone in numpy 1.24

import bpy  # noqa: E402


def import_rig(path):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    low = path.lower()
    if low.endswith(".fbx"):
        bpy.ops.import_scene.fbx(filepath=path, anim_offset=0.0)
    elif low.endswith(".gltf") or low.endswith(".glb"):
        bpy.ops.import_scene.gltf(filepath=path)
    else:
        sys.exit("rig_frames: cannot import " + path)


def skinned_meshes():
    out = []
    for o in bpy.context.scene.objects:
        if o.type == "MESH" and any(m.type == "ARMATURE" and m.object for m in o.modifiers):
            out.append(o)
    return sorted(out, key=lambda o: o.name)


def action_range():
    for o in bpy.context.scene.objects:
        if o.type == "ARMATURE" and o.animation_data and o.animation_data.action:
            a, b = o.animation_data.action.frame_range
            return float(a), float(b)
    sys.exit("rig_frames: no animated armature in the file")


def key_frames():
    frames = set()
    for o in bpy.context.scene.objects:
        if o.type == "ARMATURE" and o.animation_data and o.animation_data.action:
            for fc in o.animation_data.action.fcurves:
                frames.update(int(round(k.co.x)) for k in fc.keyframe_points)
    return sorted(frames)


def world_positions(objs, evaluated):
    dg = bpy.context.evaluated_depsgraph_get()
    pts = []
    for o in objs:
        src = o.evaluated_get(dg) if evaluated else o
        me = src.to_mesh()
        mw = src.matrix_world
        pts.extend([list(mw @ v.co) for v in me.vertices])
        src.to_mesh_clear()
    return pts


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    path, out = args[0], args[1]
    count = int(args[2]) if len(args) > 2 else 6
    import_rig(path)
    scene = bpy.context.scene
    objs = skinned_meshes()
    if not objs:
        sys.exit("rig_frames: no mesh with an armature modifier in " + path)
    b0, b1 = action_range()
    fps = scene.render.fps / scene.render.fps_base
    if len(args) > 3 and args[3] == "keys":
        keys = key_frames()
        frames = sorted({keys[int(round((len(keys) - 1) * i / (count - 1)))] for i in range(count)})
    else:
        frames = sorted({int(round(b0 + (b1 - b0) * i / (count - 1))) for i in range(count)})
    scene.frame_set(frames[0])
    result = {"file": path, "fps": fps, "frame_range": [b0, b1], "meshes": [o.name for o in objs],
              "counts": [len(o.data.vertices) for o in objs], "rest": world_positions(objs, False),
              "frames": [], "seconds_per_frame": []}
    for b in frames:
        t0 = time.perf_counter()
        scene.frame_set(b)
        pts = world_positions(objs, True)
        result["seconds_per_frame"].append(time.perf_counter() - t0)
        result["frames"].append({"blender_frame": b, "time": b / fps, "positions": pts})
    mean = sum(result["seconds_per_frame"]) / len(frames)
    result["mean_seconds_per_frame"] = mean
    print(f"BLENDER_EVAL_MS {path}: {len(result['rest'])} vertices, {len(frames)} frames, "
          f"{1000 * mean:.3f} ms per frame (frame_set + evaluated_get + to_mesh)")
    with open(out, "w") as fh:
        json.dump(result, fh)


main()
