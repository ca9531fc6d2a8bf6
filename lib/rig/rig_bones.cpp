// Bones of a rig (rig_bones.hpp).
#include "rig/rig_bones.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace deform {

namespace {

/// Add the bone of joint node `node` (name `name`) unless present.
int add_bone(RigBoneSet& s, const std::string& name, int node) {
  const auto it = s.index.find(name);
  if (it != s.index.end()) return it->second;
  const int b = static_cast<int>(s.name.size());
  s.name.push_back(name);
  s.node.push_back(node);
  s.parent.push_back(-1);
  s.inverse_bind.push_back(Eigen::Affine3d::Identity());
  s.index.emplace(name, b);
  return b;
}

/// Bind frames from the meshes' offset matrices: the first mesh naming a bone sets it; another mesh
/// whose frame differs is reported (one transform per bone cannot serve both).
void bind_frames(const aiScene& scene, const std::vector<int>& meshes, const std::vector<Eigen::Affine3d>& placement,
                 RigBoneSet& s, std::vector<char>& has_bind, std::vector<std::string>& warnings, const std::string& source) {
  for (int m : meshes) {
    const aiMesh* me = scene.mMeshes[m];
    const Eigen::Affine3d place_inv = placement[static_cast<size_t>(m)].inverse();
    for (unsigned k = 0; k < me->mNumBones; ++k) {
      const int b = s.index.at(me->mBones[k]->mName.C_Str());
      const Eigen::Affine3d ib = to_affine(me->mBones[k]->mOffsetMatrix) * place_inv;
      if (!ib.matrix().allFinite() || std::abs(ib.linear().determinant()) < 1e-12)
        throw InputError(source, "bone '" + s.name[static_cast<size_t>(b)] + "' of mesh '" + me->mName.C_Str() +
                                     "' has a bind matrix that is not finite or not invertible");
      if (!has_bind[static_cast<size_t>(b)]) {
        s.inverse_bind[static_cast<size_t>(b)] = ib, has_bind[static_cast<size_t>(b)] = 1;
      } else if (!ib.matrix().isApprox(s.inverse_bind[static_cast<size_t>(b)].matrix(), 1e-5)) {
        warnings.push_back("bone '" + s.name[static_cast<size_t>(b)] + "' has different bind frames in mesh '" +
                           me->mName.C_Str() + "' and an earlier mesh; the earlier one is used");
      }
    }
  }
}

}  // namespace

RigBoneSet collect_bones(const aiScene& scene, const RigSceneIndex& ix, const std::vector<int>& meshes,
                         const std::vector<Eigen::Affine3d>& placement, const std::vector<Eigen::Affine3d>& globals,
                         std::vector<std::string>& warnings, const std::string& source) {
  // Which joint nodes are wanted: the skin bones of the meshes, and the joints rigid parts hang from.
  std::vector<char> wanted(static_cast<size_t>(ix.nodes.size()), 0);
  std::vector<std::string> nodeless;
  for (int m : meshes) {
    const aiMesh* me = scene.mMeshes[m];
    for (unsigned k = 0; k < me->mNumBones; ++k) {
      const std::string name = me->mBones[k]->mName.C_Str();
      const int n = ix.joint_node.at(name);
      if (n >= 0) wanted[static_cast<size_t>(n)] = 1;
      else if (std::find(nodeless.begin(), nodeless.end(), name) == nodeless.end()) nodeless.push_back(name);
    }
    if (me->mNumBones == 0) wanted[static_cast<size_t>(joint_ancestor(ix, ix.mesh_node[static_cast<size_t>(m)]))] = 1;
  }
  RigBoneSet s;
  std::vector<int> bone_of_node(static_cast<size_t>(ix.nodes.size()), -1);
  for (int n = 0; n < ix.nodes.size(); ++n)  // depth-first order: parents first
    if (wanted[static_cast<size_t>(n)]) {
      const int b = add_bone(s, ix.nodes.name[static_cast<size_t>(n)], n);
      bone_of_node[static_cast<size_t>(n)] = b;
      for (int p = ix.nodes.parent[static_cast<size_t>(n)]; p >= 0; p = ix.nodes.parent[static_cast<size_t>(p)])
        if (bone_of_node[static_cast<size_t>(p)] >= 0) { s.parent[static_cast<size_t>(b)] = bone_of_node[static_cast<size_t>(p)]; break; }
    }
  for (const std::string& name : nodeless) {
    add_bone(s, name, -1);
    warnings.push_back("bone '" + name + "' has no node in the file's hierarchy: it stays at its bind pose");
  }
  std::vector<char> has_bind(s.name.size(), 0);
  bind_frames(scene, meshes, placement, s, has_bind, warnings, source);
  for (size_t b = 0; b < s.name.size(); ++b)  // a rigid part's joint: bound where the file places it
    if (!has_bind[b]) s.inverse_bind[b] = globals[static_cast<size_t>(s.node[b])].inverse();
  return s;
}

namespace {

/// Bind position of node `n` that lies under bone b's node: Bind_b * (G_b^-1 * G_n) * 0.
Eigen::Vector3d bind_position(const RigBoneSet& s, int b, int n, const std::vector<Eigen::Affine3d>& globals) {
  const Eigen::Affine3d bind = s.inverse_bind[static_cast<size_t>(b)].inverse();
  const Eigen::Affine3d rel = globals[static_cast<size_t>(s.node[static_cast<size_t>(b)])].inverse() * globals[static_cast<size_t>(n)];
  return bind * rel.translation();
}

/// A child of node `n` to aim bone b at: the first child joint that is a bone, else the first child node.
int tip_node(const RigBoneSet& s, const RigSceneIndex& ix, int n) {
  const aiNode* an = ix.ai_node[static_cast<size_t>(n)];
  int first = -1;
  for (int c = n + 1; c < ix.nodes.size(); ++c) {
    if (ix.ai_node[static_cast<size_t>(c)]->mParent != an) continue;
    if (first < 0) first = c;
    if (s.index.count(ix.nodes.name[static_cast<size_t>(c)])) return c;
  }
  return first;
}

}  // namespace

Skeleton rig_skeleton(const RigBoneSet& s, const RigSceneIndex& ix, const std::vector<Eigen::Affine3d>& globals, double diag) {
  const int nb = static_cast<int>(s.name.size());
  Skeleton sk;
  sk.joints.resize(2 * nb, 3);
  sk.bones.resize(nb, 2);
  sk.bone_parent.resize(nb);
  sk.order.resize(nb);
  const double eps = 1e-9 * std::max(diag, 1e-300);
  for (int b = 0; b < nb; ++b) {  // parents precede children (depth-first), so parents' tips exist
    const Eigen::Vector3d src = s.inverse_bind[static_cast<size_t>(b)].inverse().translation();
    const int p = s.parent[static_cast<size_t>(b)];
    Eigen::Vector3d tip = src;
    const int n = s.node[static_cast<size_t>(b)];
    const int c = n >= 0 ? tip_node(s, ix, n) : -1;
    if (c >= 0) tip = bind_position(s, b, c, globals);
    if ((tip - src).norm() <= eps && p >= 0) {
      const Eigen::Vector3d d = sk.joints.row(nb + p).transpose() - sk.joints.row(p).transpose();
      tip = src + 0.5 * d;
    }
    if ((tip - src).norm() <= eps) {
      const Eigen::Vector3d y = s.inverse_bind[static_cast<size_t>(b)].inverse().linear().col(1).normalized();
      tip = src + 0.05 * std::max(diag, 1e-6) * (y.allFinite() ? y : Eigen::Vector3d::UnitY());
    }
    sk.joints.row(b) = src.transpose();
    sk.joints.row(nb + b) = tip.transpose();
    sk.bones(b, 0) = b, sk.bones(b, 1) = nb + b;
    sk.bone_parent(b) = p;
    sk.order(b) = b;
  }
  return sk;
}

}  // namespace deform
