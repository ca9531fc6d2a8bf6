# lib/gltf: sequences out as binary glTF 2.0 (.glb): the first frame's mesh, one morph target per
# further frame and an animation of the morph weights (docs/DESIGN.md section 5.7).
deform_module(gltf DEPS deform_core deform_mesh nlohmann_json::nlohmann_json)
