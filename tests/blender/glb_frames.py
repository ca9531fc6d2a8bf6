"""Blender side of tests/blender: import a .glb written by deform, evaluate its mesh at Blender frames.

    blender -b --factory-startup --python glb_frames.py -- IN.glb OUT.json FRAME [FRAME ...]

For every Blender frame given (Blender's glTF importer puts animation time 0 at frame 0 and converts
times with the scene's fps, 24 by default), the evaluated mesh (depsgraph: shape keys driven by the
imported animation) is dumped in world coordinates, with the importer's Y-up -> Z-up conversion
((x, y, z)_glTF -> (x, -z, y)_Blender) undone, so the positions are deform's own coordinates:
{"frames": {"F": [[x, y, z], ...]}, "fps": scene fps, "vertices": n, "shape_keys": k, "uv": [[u, v], ...]
per vertex if the mesh has a UV layer (Blender's v up, as in OBJ)}.
"""
import json
import sys

import numpy

numpy.bool = bool  # Debian's Blender 3.4 glTF importer calls numpy.bool, gone in numpy 1.24

import bpy  # noqa: E402


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    glb, out, frames = args[0], args[1], [int(a) for a in args[2:]]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=glb)
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    if len(meshes) != 1:
        sys.exit(f"glb_frames: expected one mesh object, found {len(meshes)}")
    obj = meshes[0]
    scene = bpy.context.scene
    result = {"fps": scene.render.fps / scene.render.fps_base, "frames": {},
              "shape_keys": len(obj.data.shape_keys.key_blocks) if obj.data.shape_keys else 0}
    if obj.data.uv_layers:
        uv = [None] * len(obj.data.vertices)
        layer = obj.data.uv_layers.active.data
        for loop in obj.data.loops:
            uv[loop.vertex_index] = list(layer[loop.index].uv)
        result["uv"] = uv
    for f in frames:
        scene.frame_set(f)
        dg = bpy.context.evaluated_depsgraph_get()
        ev = obj.evaluated_get(dg)
        me = ev.to_mesh()
        mw = ev.matrix_world
        pts = []
        for v in me.vertices:
            w = mw @ v.co
            pts.append([w.x, w.z, -w.y])  # undo (x, y, z) -> (x, -z, y)
        result["vertices"] = len(pts)
        result["frames"][str(f)] = pts
        ev.to_mesh_clear()
    with open(out, "w") as fh:
        json.dump(result, fh)


main()
