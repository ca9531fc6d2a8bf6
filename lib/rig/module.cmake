# lib/rig: skinned characters read through assimp (Debian libassimp-dev: FBX, glTF 2.0, COLLADA, .x,
# ...): the bind-pose rest mesh, the skeleton from the joint hierarchy, the bind matrices, the asset's
# skin weights, and the animations sampled at job frames (issue 16). Knows nothing of job files.
find_package(assimp REQUIRED)
deform_module(rig DEPS deform_core deform_mesh deform_skinning assimp::assimp nlohmann_json::nlohmann_json)
