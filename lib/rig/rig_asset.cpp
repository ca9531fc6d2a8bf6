// Reading a rig file through assimp (rig_asset.hpp).
#include "rig/rig_asset.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <filesystem>

#include "core/error.hpp"
#include "rig/rig_animation_import.hpp"
#include "rig/rig_bones.hpp"
#include "rig/rig_gltf_samplers.hpp"
#include "rig/rig_mesh_merge.hpp"
#include "rig/rig_scene.hpp"

namespace deform {

namespace {

const aiScene* import_scene(Assimp::Importer& importer, const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "no such file");
  // Triangulate only: no joining of vertices (rig_asset.hpp welds in its own documented order), no
  // validation step that would drop what the checks below report by name.
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene) throw InputError(path, std::string("assimp cannot read it: ") + importer.GetErrorString());
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw InputError(path, "assimp read it only in part (an incomplete scene)");
  return scene;
}

bool is_fbx(const aiScene& scene) {
  if (!scene.mMetaData) return false;
  aiString fmt;
  return scene.mMetaData->Get("SourceAsset_Format", fmt) && std::string(fmt.C_Str()).find("FBX") != std::string::npos;
}

double diagonal(const Eigen::MatrixXd& V) {
  return V.rows() ? (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm() : 0.0;
}

}  // namespace

RigAsset read_rig(const std::string& path, const RigImportOptions& options) {
  Assimp::Importer importer;
  const aiScene* scene = import_scene(importer, path);
  RigAsset out;
  out.source = path;
  const RigSceneIndex ix = index_scene(*scene, path);
  const std::vector<int> meshes = select_rig_meshes(*scene, ix, options.mesh, path);
  const std::vector<Eigen::Affine3d> globals = node_globals(ix.nodes, ix.nodes.local);
  std::vector<Eigen::Affine3d> placement(scene->mNumMeshes, Eigen::Affine3d::Identity());
  for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    if (ix.mesh_node[m] >= 0) placement[m] = globals[static_cast<size_t>(ix.mesh_node[m])];
  const RigBoneSet bones = collect_bones(*scene, ix, meshes, placement, globals, out.warnings, path);
  merge_rig_meshes(*scene, ix, meshes, placement, bones, out);
  if (out.rest.F.rows() == 0) throw InputError(path, "the skinned meshes have no triangle");
  out.skeleton = rig_skeleton(bones, ix, globals, diagonal(out.rest.V));
  out.bone_names = bones.name;
  out.bone_node = bones.node;
  out.inverse_bind = bones.inverse_bind;
  out.nodes = ix.nodes;
  out.animations = import_animations(*scene, ix, is_fbx(*scene), out.warnings, path);
  // assimp drops glTF's STEP and CUBICSPLINE modes (rig_animation.hpp): read them from the file
  if (is_gltf_path(path)) apply_gltf_mode_channels(read_gltf_mode_channels(path), out.nodes, out.animations, out.warnings, path);
  if (out.dropped_faces > 0)
    out.warnings.push_back(std::to_string(out.dropped_faces) + " faces dropped (points, lines, or degenerate after welding)");
  return out;
}

}  // namespace deform
