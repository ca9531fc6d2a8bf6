// Bone transforms of a rig (rig_pose.hpp).
#include "rig/rig_pose.hpp"

#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace deform {

bool orthonormal_to_single_precision(const Eigen::Matrix3d& L) {
  return (L.transpose() * L - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-5 && L.determinant() > 0;
}

std::vector<Eigen::Affine3d> rig_bone_transforms(const RigAsset& asset, const std::vector<Eigen::Affine3d>& global) {
  const int nb = asset.bone_count();
  std::vector<Eigen::Affine3d> T(static_cast<size_t>(nb), Eigen::Affine3d::Identity());
  for (int b = 0; b < nb; ++b) {
    const int n = asset.bone_node[static_cast<size_t>(b)];
    if (n < 0) continue;
    Eigen::Affine3d& t = T[static_cast<size_t>(b)];
    t = global[static_cast<size_t>(n)] * asset.inverse_bind[static_cast<size_t>(b)];
    // Files store single-precision matrices, so a product of them is orthonormal only to ~1e-7: every
    // rigid bone would be a stretch to the methods (bone_stretch.hpp's rigid test is 1e-12), blended
    // per face in log space for nothing. A linear part orthonormal to single precision is read as the
    // rotation it encodes (as rotation_of below does): the matrix of its normalised quaternion.
    if (orthonormal_to_single_precision(t.linear())) t.linear() = Eigen::Quaterniond(t.linear()).normalized().toRotationMatrix();
  }
  return T;
}

std::vector<Eigen::Affine3d> rig_static_pose(const RigAsset& asset) {
  return rig_bone_transforms(asset, node_globals(asset.nodes, asset.nodes.local));
}

std::vector<Eigen::Affine3d> rig_pose_at(const RigAsset& asset, const RigAnimation& animation, double seconds) {
  return rig_bone_transforms(asset, node_globals(asset.nodes, sample_node_locals(asset.nodes, animation, seconds)));
}

namespace {

/// The rotation of T's linear part. A part orthonormal to single precision (the common rigid pose;
/// files store floats) goes through the normalised quaternion, which is its nearest rotation to
/// first order, without an SVD; any other through the rotation of its polar decomposition.
Eigen::Quaterniond rotation_of(const Eigen::Affine3d& T) {
  const Eigen::Matrix3d& L = T.linear();
  if (orthonormal_to_single_precision(L)) return Eigen::Quaterniond(L).normalized();
  Eigen::Matrix3d R, S;
  T.computeRotationScaling(&R, &S);
  return Eigen::Quaterniond(R).normalized();
}

/// Rotation vector of a unit quaternion, angle in [0, pi].
Eigen::Vector3d rotation_vector(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  return q.vec() * (2 * std::atan2(s, q.w()) / s);
}

/// The representative r + 2 pi k * axis of rotation vector r nearest `near`.
Eigen::Vector3d unwrap(const Eigen::Vector3d& r, const Eigen::Vector3d& near) {
  const double a = r.norm();
  if (a < 1e-12) {  // the identity: any axis; use the previous vector's
    const double n = near.norm();
    if (n < kPi) return r;
    const double k = std::round(n / (2 * kPi));
    return near / n * (2 * kPi * k);
  }
  const Eigen::Vector3d axis = r / a;
  const double along = near.dot(axis);
  const double k = std::round((along - a) / (2 * kPi));
  return axis * (a + 2 * kPi * k);
}

}  // namespace

Eigen::MatrixXd relative_rotation_vectors(const RigAsset& asset, const std::vector<Eigen::Affine3d>& T,
                                          const Eigen::MatrixXd* previous) {
  const int nb = asset.bone_count();
  Eigen::MatrixXd out(nb, 3);
  std::vector<Eigen::Quaterniond> R(static_cast<size_t>(nb));
  for (int b = 0; b < nb; ++b) R[static_cast<size_t>(b)] = rotation_of(T[static_cast<size_t>(b)]);
  for (int b = 0; b < nb; ++b) {
    const int p = asset.skeleton.bone_parent(b);
    const Eigen::Quaterniond q = p < 0 ? R[static_cast<size_t>(b)] : R[static_cast<size_t>(p)].conjugate() * R[static_cast<size_t>(b)];
    Eigen::Vector3d r = rotation_vector(q);
    if (previous) r = unwrap(r, previous->row(b).transpose());
    out.row(b) = r.transpose();
  }
  return out;
}

RigFrames sample_rig_frames(const RigAsset& asset, const RigAnimation& animation, const std::vector<double>& seconds) {
  RigFrames f;
  f.transforms.reserve(seconds.size());
  f.relative_rotvecs.reserve(seconds.size());
  for (size_t i = 0; i < seconds.size(); ++i) {
    f.transforms.push_back(rig_pose_at(asset, animation, seconds[i]));
    for (int b = 0; b < asset.bone_count(); ++b)
      if (!f.transforms.back()[static_cast<size_t>(b)].matrix().allFinite())
        throw InputError(asset.source, "animation '" + animation.name + "' gives bone '" + asset.bone_names[static_cast<size_t>(b)] +
                                           "' a transform that is not finite at t = " + std::to_string(seconds[i]) + " s");
    f.relative_rotvecs.push_back(relative_rotation_vectors(asset, f.transforms.back(), i ? &f.relative_rotvecs[i - 1] : nullptr));
  }
  return f;
}

}  // namespace deform
