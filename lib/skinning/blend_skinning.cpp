#include "skinning/blend_skinning.hpp"

#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/bone_stretch.hpp"

namespace deform {
namespace {
void check(const Eigen::MatrixXd& V, const SparseWeights& w, const BoneTransforms& T, const char* where) {
  if (w.rows() != V.rows())
    throw InternalError(where, "skinning got weights for " + std::to_string(w.rows()) + " vertices; the mesh has " +
                                   std::to_string(V.rows()));
  for (int b : w.bone)
    if (b < 0 || b >= static_cast<int>(T.size()))
      throw InternalError(where, "a vertex weight names bone " + std::to_string(b) + "; the pose has " +
                                     std::to_string(T.size()) + " transforms");
}
}  // namespace

Eigen::MatrixXd linear_blend_skinning(const Eigen::MatrixXd& V, const SparseWeights& weights,
                                      const BoneTransforms& transforms) {
  check(V, weights, transforms, "linear_blend_skinning");
  // The bones' top 3 x 4 rows copied contiguous: a 4 x 4 matrix's top rows are a strided block that
  // the compiler sums entry by entry; a 3 x 4 matrix is summed in vector registers (same products and
  // sums in the same order, so the same bits). Assets weight 4-5 bones per vertex: this is the loop.
  std::vector<Eigen::Matrix<double, 3, 4>, Eigen::aligned_allocator<Eigen::Matrix<double, 3, 4>>> T(transforms.size());
  for (size_t b = 0; b < transforms.size(); ++b) T[b] = transforms[b].matrix().topRows<3>();
  Eigen::MatrixXd out(V.rows(), 3);
  parallel_for(V.rows(), 4096, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      Eigen::Matrix<double, 3, 4> M = Eigen::Matrix<double, 3, 4>::Zero();
      for (int e = weights.offset[i]; e < weights.offset[i + 1]; ++e) M += weights.weight[e] * T[weights.bone[e]];
      out.row(i) = (M.leftCols<3>() * V.row(i).transpose() + M.col(3)).transpose();
    }
  });
  return out;
}

namespace {

/// Dual quaternion skinning of rigid transforms (the linear parts are rotations).
Eigen::MatrixXd rigid_dual_quaternion_skinning(const Eigen::MatrixXd& V, const SparseWeights& weights,
                                               const BoneTransforms& transforms) {
  // Bone dual quaternions q0 + eps qe with qe = 0.5 t q0 (t as a pure quaternion).
  const size_t nb = transforms.size();
  std::vector<Eigen::Quaterniond> q0(nb), qe(nb);
  for (size_t b = 0; b < nb; ++b) {
    q0[b] = Eigen::Quaterniond(transforms[b].linear()).normalized();
    const Eigen::Vector3d t = transforms[b].translation();
    const Eigen::Quaterniond tq(0, t.x(), t.y(), t.z());
    qe[b].coeffs() = 0.5 * (tq * q0[b]).coeffs();
  }
  Eigen::MatrixXd out(V.rows(), 3);
  parallel_for(V.rows(), 4096, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      Eigen::Vector4d a = Eigen::Vector4d::Zero(), d = Eigen::Vector4d::Zero();
      const int e0 = weights.offset[i];
      for (int e = e0; e < weights.offset[i + 1]; ++e) {
        const int b = weights.bone[e];
        const double s = q0[b].coeffs().dot(q0[weights.bone[e0]].coeffs()) < 0 ? -1.0 : 1.0;
        a += s * weights.weight[e] * q0[b].coeffs();
        d += s * weights.weight[e] * qe[b].coeffs();
      }
      const double n = a.norm();
      if (n == 0) {
        out.row(i) = V.row(i);
        continue;
      }
      Eigen::Quaterniond r, de;
      r.coeffs() = a / n;
      de.coeffs() = d / n;
      // translation = 2 * de * conj(r), vector part
      const Eigen::Vector3d t = 2.0 * (de * r.conjugate()).vec();
      out.row(i) = (r * Eigen::Vector3d(V.row(i)) + t).transpose();
    }
  });
  return out;
}

/// The rigid parts C_b and the scale/shear parts P_b (3x4, x -> P x) of Kavan's two phases
/// (dual_quaternion_skinning), for a pose with a bone that is not rigid.
void split_scale(const BoneTransforms& transforms, const Eigen::MatrixXd* pivots, BoneTransforms& rigid,
                 std::vector<Eigen::Matrix<double, 3, 4>>& scale) {
  const size_t nb = transforms.size();
  if (pivots && static_cast<size_t>(pivots->rows()) != nb)
    throw InternalError("dual_quaternion_skinning", "got " + std::to_string(pivots->rows()) + " pivots for " +
                                                        std::to_string(nb) + " bones");
  rigid = transforms;
  scale.assign(nb, Eigen::Matrix<double, 3, 4>::Identity());
  for (size_t b = 0; b < nb; ++b) {
    if (is_rotation(transforms[b].linear())) continue;
    const Eigen::Vector3d c = pivots ? Eigen::Vector3d(pivots->row(static_cast<Eigen::Index>(b))) : Eigen::Vector3d::Zero();
    Eigen::Matrix3d R, S;
    bone_polar(transforms[b].linear(), R, S);
    scale[b].leftCols<3>() = S;
    scale[b].col(3) = c - S * c;
    rigid[b].linear() = R;
    rigid[b].translation() = transforms[b] * c - R * c;
  }
}

}  // namespace

Eigen::MatrixXd dual_quaternion_skinning(const Eigen::MatrixXd& V, const SparseWeights& weights,
                                         const BoneTransforms& transforms, const Eigen::MatrixXd* pivots) {
  check(V, weights, transforms, "dual_quaternion_skinning");
  bool all_rigid = true;
  for (const Eigen::Affine3d& T : transforms) all_rigid = all_rigid && is_rotation(T.linear());
  if (all_rigid) return rigid_dual_quaternion_skinning(V, weights, transforms);
  BoneTransforms rigid;
  std::vector<Eigen::Matrix<double, 3, 4>> scale;
  split_scale(transforms, pivots, rigid, scale);
  // Phase one: the scale/shear parts blended linearly (LBS of the P_b).
  Eigen::MatrixXd Vs(V.rows(), 3);
  parallel_for(V.rows(), 4096, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      if (weights.offset[i] == weights.offset[i + 1]) {  // no bone: left in place, as phase two does
        Vs.row(i) = V.row(i);
        continue;
      }
      Eigen::Matrix<double, 3, 4> M = Eigen::Matrix<double, 3, 4>::Zero();
      for (int e = weights.offset[i]; e < weights.offset[i + 1]; ++e) M += weights.weight[e] * scale[weights.bone[e]];
      Vs.row(i) = (M.leftCols<3>() * V.row(i).transpose() + M.col(3)).transpose();
    }
  });
  // Phase two: the rigid parts by dual quaternions, on the scaled positions.
  return rigid_dual_quaternion_skinning(Vs, weights, rigid);
}

}  // namespace deform
