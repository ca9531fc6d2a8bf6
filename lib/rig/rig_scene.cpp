// The assimp scene's nodes and meshes (rig_scene.hpp).
#include "rig/rig_scene.hpp"

#include <cmath>

#include "core/error.hpp"

namespace deform {

Eigen::Affine3d to_affine(const aiMatrix4x4& m) {
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  const ai_real* r[3] = {m[0], m[1], m[2]};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a.linear()(i, j) = r[i][j];
    a.translation()(i) = r[i][3];
  }
  return a;
}

namespace {

void add_node(const aiNode* n, int parent, RigSceneIndex& ix, const std::string& source) {
  const int me = ix.nodes.size();
  ix.nodes.name.emplace_back(n->mName.C_Str());
  ix.nodes.parent.push_back(parent);
  ix.nodes.local.push_back(to_affine(n->mTransformation));
  if (!ix.nodes.local.back().matrix().allFinite())
    throw InputError(source, "node '" + ix.nodes.name.back() + "' has a transform that is not finite");
  ix.ai_node.push_back(n);
  for (unsigned k = 0; k < n->mNumMeshes; ++k) {
    const unsigned m = n->mMeshes[k];
    if (m < ix.mesh_node.size() && ix.mesh_node[m] < 0) ix.mesh_node[m] = me;
  }
  for (unsigned c = 0; c < n->mNumChildren; ++c) add_node(n->mChildren[c], me, ix, source);
}

std::string mesh_list(const aiScene& scene) {
  std::string out;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* me = scene.mMeshes[m];
    out += (m ? ", '" : "'") + std::string(me->mName.C_Str()) + "' (" + std::to_string(me->mNumVertices) +
           " vertices, " + std::to_string(me->mNumBones) + " bones)";
  }
  return out.empty() ? "no mesh" : out;
}

}  // namespace

RigSceneIndex index_scene(const aiScene& scene, const std::string& source) {
  RigSceneIndex ix;
  ix.mesh_node.assign(scene.mNumMeshes, -1);
  if (scene.mRootNode) add_node(scene.mRootNode, -1, ix, source);
  std::unordered_map<std::string, int> first;
  for (int i = 0; i < ix.nodes.size(); ++i) first.emplace(ix.nodes.name[static_cast<size_t>(i)], i);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m)
    for (unsigned b = 0; b < scene.mMeshes[m]->mNumBones; ++b) {
      const std::string name = scene.mMeshes[m]->mBones[b]->mName.C_Str();
      const auto it = first.find(name);
      ix.joint_node.emplace(name, it == first.end() ? -1 : it->second);
    }
  return ix;
}

int joint_ancestor(const RigSceneIndex& index, int node) {
  for (int n = node; n >= 0; n = index.nodes.parent[static_cast<size_t>(n)]) {
    const auto it = index.joint_node.find(index.nodes.name[static_cast<size_t>(n)]);
    if (it != index.joint_node.end() && it->second == n) return n;
  }
  return -1;
}

std::vector<int> select_rig_meshes(const aiScene& scene, const RigSceneIndex& index, const std::string& name,
                                   const std::string& source) {
  std::vector<int> out;
  bool named = false;
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* me = scene.mMeshes[m];
    if (!name.empty() && name != me->mName.C_Str()) continue;
    named = true;
    const bool rigid_part = index.mesh_node[m] >= 0 && joint_ancestor(index, index.mesh_node[m]) >= 0;
    if ((me->mNumBones > 0 || rigid_part) && me->mNumVertices > 0 && me->mNumFaces > 0) out.push_back(static_cast<int>(m));
  }
  if (!name.empty() && !named)
    throw InputError(source, "no mesh named '" + name + "'; the file has " + mesh_list(scene));
  if (out.empty())
    throw InputError(source, std::string(name.empty() ? "no skinned mesh" : "mesh '" + name + "' is not skinned") +
                                 " (a mesh with bones, or one under a bone's node); the file has " + mesh_list(scene));
  return out;
}

}  // namespace deform
