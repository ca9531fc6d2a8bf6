// Welding and merging the rig's meshes (rig_mesh_merge.hpp).
#include "rig/rig_mesh_merge.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include "core/error.hpp"

namespace deform {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

/// Welded index of every assimp vertex of `me`: bitwise-equal positions share the first one's index.
Eigen::VectorXi weld(const aiMesh* me, int base, int& count, const std::string& source) {
  std::map<std::array<float, 3>, int> seen;
  Eigen::VectorXi to(me->mNumVertices);
  for (unsigned v = 0; v < me->mNumVertices; ++v) {
    const aiVector3D& p = me->mVertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(source, "mesh '" + std::string(me->mName.C_Str()) + "' vertex " + std::to_string(v) + " is not finite");
    const std::array<float, 3> key{{p.x + 0.0f, p.y + 0.0f, p.z + 0.0f}};  // + 0: -0 welds with 0
    const auto it = seen.emplace(key, base + count);
    if (it.second) ++count;
    to(v) = it.first->second;
  }
  return to;
}

/// Assimp's weights of one mesh on the welded vertices (a welded vertex takes its first corner's).
void mesh_weights(const aiMesh* me, const Eigen::VectorXi& to, const std::vector<char>& first_corner,
                  const RigBoneSet& bones, Triplets& w, const std::string& source) {
  for (unsigned k = 0; k < me->mNumBones; ++k) {
    const aiBone* bone = me->mBones[k];
    const int b = bones.index.at(bone->mName.C_Str());
    for (unsigned i = 0; i < bone->mNumWeights; ++i) {
      const aiVertexWeight& vw = bone->mWeights[i];
      if (vw.mVertexId >= me->mNumVertices) continue;  // assimp's validation would refuse; ignore
      if (!std::isfinite(vw.mWeight) || vw.mWeight < 0)
        throw InputError(source, "bone '" + bones.name[static_cast<size_t>(b)] + "' has a weight that is negative or not finite");
      if (vw.mWeight > 0 && first_corner[vw.mVertexId]) w.emplace_back(to(vw.mVertexId), b, vw.mWeight);
    }
  }
}

/// Give each vertex without weight the row of its nearest weighted vertex of the same part.
void repair_unweighted(RigAsset& out, Eigen::SparseMatrix<double, Eigen::RowMajor>& W) {
  const Eigen::VectorXd sums = W * Eigen::VectorXd::Ones(W.cols());
  Triplets extra;
  for (Eigen::Index v = 0; v < W.rows(); ++v) {
    if (sums(v) > 0) continue;
    Eigen::Index best = -1;
    double bd = INFINITY;
    for (Eigen::Index u = 0; u < W.rows(); ++u)
      if (sums(u) > 0 && out.part(u) == out.part(v)) {
        const double d = (out.rest.V.row(u) - out.rest.V.row(v)).squaredNorm();
        if (d < bd) bd = d, best = u;
      }
    if (best < 0)
      throw InputError(out.source, "mesh '" + out.part_names[static_cast<size_t>(out.part(v))] + "' has bones but no vertex weight");
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W, best); it; ++it) extra.emplace_back(v, it.col(), it.value());
    ++out.repaired_vertices;
  }
  if (extra.empty()) return;
  Eigen::SparseMatrix<double, Eigen::RowMajor> add(W.rows(), W.cols());
  add.setFromTriplets(extra.begin(), extra.end());
  W += add;
  out.warnings.push_back(std::to_string(out.repaired_vertices) + " skinned vertices had no weight and follow their nearest weighted vertex");
}

/// The merged mesh while it is built.
struct Building {
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector2d> uv, corner_uv;
  std::vector<std::array<int, 3>> F;
  std::vector<int> part;
  Triplets w;
};

Eigen::Vector2d tex(const aiMesh* me, unsigned v) {
  return me->HasTextureCoords(0) ? Eigen::Vector2d(me->mTextureCoords[0][v].x, me->mTextureCoords[0][v].y)
                                 : Eigen::Vector2d::Zero();
}

/// Append scene mesh m, welded and placed, with its faces, texture coordinates and weights.
void append_mesh(const aiScene& scene, const RigSceneIndex& ix, int m, const Eigen::Affine3d& place,
                 const RigBoneSet& bones, Building& b, RigAsset& out) {
  const aiMesh* me = scene.mMeshes[m];
  const int base = static_cast<int>(b.V.size()), p = static_cast<int>(out.part_names.size());
  int count = 0;
  const Eigen::VectorXi to = weld(me, base, count, out.source);
  std::vector<char> first(me->mNumVertices, 0), placed(static_cast<size_t>(count), 0);
  b.V.resize(static_cast<size_t>(base + count));
  b.uv.resize(b.V.size(), Eigen::Vector2d::Zero());
  b.part.resize(b.V.size(), p);
  for (unsigned v = 0; v < me->mNumVertices; ++v) {
    if (placed[static_cast<size_t>(to(v) - base)]) continue;  // a later corner of a welded vertex
    placed[static_cast<size_t>(to(v) - base)] = first[v] = 1;
    const aiVector3D& q = me->mVertices[v];
    b.V[static_cast<size_t>(to(v))] = place * Eigen::Vector3d(q.x, q.y, q.z);
    b.uv[static_cast<size_t>(to(v))] = tex(me, v);
  }
  for (unsigned f = 0; f < me->mNumFaces; ++f) {
    const aiFace& face = me->mFaces[f];
    if (face.mNumIndices != 3) { ++out.dropped_faces; continue; }
    const std::array<int, 3> t{{to(face.mIndices[0]), to(face.mIndices[1]), to(face.mIndices[2])}};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) { ++out.dropped_faces; continue; }
    b.F.push_back(t);
    for (int c = 0; c < 3; ++c) b.corner_uv.push_back(tex(me, face.mIndices[c]));
  }
  if (me->mNumBones > 0) {
    mesh_weights(me, to, first, bones, b.w, out.source);
  } else {  // a rigid part: weight 1 on the joint it hangs from
    const int n = joint_ancestor(ix, ix.mesh_node[static_cast<size_t>(m)]);
    const int bone = bones.index.at(ix.nodes.name[static_cast<size_t>(n)]);
    for (int v = base; v < base + count; ++v) b.w.emplace_back(v, bone, 1.0);
  }
  out.source_vertex.push_back(to);
  out.part_names.emplace_back(me->mName.C_Str());
  out.part_mesh.push_back(m);
}

/// Normalised weight rows, and the bones no vertex weighs.
void finish_weights(Building& b, int nb, RigAsset& out) {
  const Eigen::Index nv = out.rest.V.rows();
  Eigen::SparseMatrix<double, Eigen::RowMajor> W(nv, nb);
  W.setFromTriplets(b.w.begin(), b.w.end());  // duplicates (a bone named twice for a vertex) are summed
  repair_unweighted(out, W);
  const Eigen::VectorXd sums = W * Eigen::VectorXd::Ones(nb);
  for (Eigen::Index v = 0; v < W.outerSize(); ++v)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W, v); it; ++it) it.valueRef() /= sums(v);
  W.makeCompressed();
  out.weights = W;
  const Eigen::VectorXd col = W.transpose() * Eigen::VectorXd::Ones(nv);
  for (int k = 0; k < nb; ++k)
    if (!(col(k) > 0)) out.unweighted_bones.push_back(k);
}

}  // namespace

void merge_rig_meshes(const aiScene& scene, const RigSceneIndex& ix, const std::vector<int>& meshes,
                      const std::vector<Eigen::Affine3d>& placement, const RigBoneSet& bones, RigAsset& out) {
  Building b;
  bool any_uv = false;
  for (int m : meshes) {
    append_mesh(scene, ix, m, placement[static_cast<size_t>(m)], bones, b, out);
    any_uv = any_uv || scene.mMeshes[m]->HasTextureCoords(0);
  }
  const int nv = static_cast<int>(b.V.size());
  out.rest.V.resize(nv, 3);
  for (int v = 0; v < nv; ++v) out.rest.V.row(v) = b.V[static_cast<size_t>(v)].transpose();
  out.rest.F.resize(static_cast<Eigen::Index>(b.F.size()), 3);
  for (size_t f = 0; f < b.F.size(); ++f) out.rest.F.row(static_cast<Eigen::Index>(f)) << b.F[f][0], b.F[f][1], b.F[f][2];
  out.part = Eigen::Map<Eigen::VectorXi>(b.part.data(), nv);
  out.uv.resize(any_uv ? nv : 0, 2);
  out.corner_uv.resize(any_uv ? static_cast<Eigen::Index>(b.corner_uv.size()) : 0, 2);
  if (any_uv) {
    for (int v = 0; v < nv; ++v) out.uv.row(v) = b.uv[static_cast<size_t>(v)].transpose();
    for (size_t c = 0; c < b.corner_uv.size(); ++c) out.corner_uv.row(static_cast<Eigen::Index>(c)) = b.corner_uv[c].transpose();
  }
  finish_weights(b, static_cast<int>(bones.name.size()), out);
}

}  // namespace deform
