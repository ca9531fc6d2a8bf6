#include "skinning/skeleton.hpp"

#include <cmath>

#include "core/error.hpp"

namespace deform {

Skeleton make_skeleton(const Eigen::MatrixXd& joints, const Eigen::MatrixXi& bones, const std::string& source) {
  const int nj = static_cast<int>(joints.rows()), nb = static_cast<int>(bones.rows());
  if (nj > 0 && joints.cols() != 3) throw InputError(source, "joints must have 3 coordinates");
  if (nb == 0) throw InputError(source, "the skeleton has no bones");
  if (bones.cols() != 2) throw InputError(source, "bones must have 2 joint indices");
  Skeleton s;
  s.joints = joints;
  s.bones = bones;
  // ending_at[j] = the bone whose target is joint j: a tree lets at most one bone end at a joint.
  std::vector<int> ending_at(nj, -1);
  for (int b = 0; b < nb; ++b) {
    for (int c = 0; c < 2; ++c)
      if (bones(b, c) < 0 || bones(b, c) >= nj)
        throw InputError(source, "bone " + std::to_string(b) + " names joint " + std::to_string(bones(b, c)) +
                                     " (0-based); the skeleton has " + std::to_string(nj) + " joints");
    if (bones(b, 0) == bones(b, 1))
      throw InputError(source, "bone " + std::to_string(b) + " goes from joint " + std::to_string(bones(b, 0)) +
                                   " to itself");
    int& e = ending_at[bones(b, 1)];
    if (e >= 0)
      throw InputError(source, "bones " + std::to_string(e) + " and " + std::to_string(b) + " both end at joint " +
                                   std::to_string(bones(b, 1)) + ": a skeleton must be a tree");
    e = b;
  }
  s.bone_parent.resize(nb);
  for (int b = 0; b < nb; ++b) s.bone_parent(b) = ending_at[bones(b, 0)];
  // Topological order by repeated passes (skeletons have tens of bones); a pass without progress
  // means a cycle.
  std::vector<char> placed(nb, 0);
  s.order.resize(nb);
  int n = 0;
  while (n < nb) {
    const int before = n;
    for (int b = 0; b < nb; ++b)
      if (!placed[b] && (s.bone_parent(b) < 0 || placed[s.bone_parent(b)])) {
        placed[b] = 1;
        s.order(n++) = b;
      }
    if (n == before) {
      int b = 0;
      while (placed[b]) ++b;
      throw InputError(source, "bone " + std::to_string(b) + " lies on a cycle of bones: a skeleton must be a tree");
    }
  }
  return s;
}

Skeleton make_skeleton(const TgfSkeleton& tgf, const std::string& source) {
  return make_skeleton(tgf.joints, tgf.bones, source);
}

namespace {

/// The kinematic chain of both forward_kinematics overloads: bone b's local transform
/// x -> t_b + q_b K_b (x - s_b) + s_b (scale along the rest axes, rotation about the rest source
/// joint, then translation), composed parents first. Without translations and scales this is the
/// rotation-only chain, operation for operation.
BoneTransforms compose_chain(const Skeleton& skeleton, const std::vector<Eigen::Quaterniond>& relative,
                             const BoneLocalTRS* local, const Eigen::Vector3d& root_translation) {
  const int nb = skeleton.bone_count();
  const bool has_t = local && local->translations.size() > 0, has_s = local && local->scales.size() > 0;
  BoneTransforms T(nb);
  for (int i = 0; i < nb; ++i) {
    const int b = skeleton.order(i), p = skeleton.bone_parent(b);
    const Eigen::Vector3d s = skeleton.joints.row(skeleton.bones(b, 0)).transpose();
    Eigen::Affine3d L = Eigen::Affine3d::Identity();
    L.linear() = relative[b].normalized().toRotationMatrix();
    if (has_s) L.linear() = L.linear() * local->scales.row(b).transpose().asDiagonal();
    L.translation() = s - L.linear() * s;
    if (has_t) L.translation() += local->translations.row(b).transpose();
    if (p < 0) {
      Eigen::Affine3d root = Eigen::Affine3d::Identity();
      root.translation() = root_translation;
      T[b] = root * L;
    } else {
      T[b] = T[p] * L;
    }
  }
  return T;
}

}  // namespace

BoneTransforms forward_kinematics(const Skeleton& skeleton, const std::vector<Eigen::Quaterniond>& relative,
                                  const Eigen::Vector3d& root_translation) {
  const int nb = skeleton.bone_count();
  if (static_cast<int>(relative.size()) != nb)
    throw InternalError("forward_kinematics", "the pose has " + std::to_string(relative.size()) +
                                                  " rotations; the skeleton has " + std::to_string(nb) + " bones");
  return compose_chain(skeleton, relative, nullptr, root_translation);
}

BoneTransforms forward_kinematics(const Skeleton& skeleton, const std::vector<Eigen::Quaterniond>& relative,
                                  const BoneLocalTRS& local, const Eigen::Vector3d& root_translation) {
  const int nb = skeleton.bone_count();
  const bool has_t = local.translations.size() > 0, has_s = local.scales.size() > 0;
  if (static_cast<int>(relative.size()) != nb || (has_t && (local.translations.rows() != nb || local.translations.cols() != 3)) ||
      (has_s && (local.scales.rows() != nb || local.scales.cols() != 3)))
    throw InternalError("forward_kinematics", "the pose has " + std::to_string(relative.size()) + " rotations, " +
                                                  std::to_string(local.translations.rows()) + " translations and " +
                                                  std::to_string(local.scales.rows()) + " scales; the skeleton has " +
                                                  std::to_string(nb) + " bones");
  return compose_chain(skeleton, relative, &local, root_translation);
}

Eigen::MatrixXd bone_pivots(const Skeleton& skeleton) {
  Eigen::MatrixXd P(skeleton.bone_count(), 3);
  for (int b = 0; b < skeleton.bone_count(); ++b) P.row(b) = skeleton.joints.row(skeleton.bones(b, 0));
  return P;
}

Eigen::MatrixXd posed_bone_endpoints(const Skeleton& skeleton, const BoneTransforms& transforms) {
  const int nb = skeleton.bone_count();
  Eigen::MatrixXd P(2 * nb, 3);
  for (int b = 0; b < nb; ++b)
    for (int c = 0; c < 2; ++c)
      P.row(2 * b + c) = (transforms[b] * Eigen::Vector3d(skeleton.joints.row(skeleton.bones(b, c)))).transpose();
  return P;
}

int pose_frame_count(const Eigen::MatrixXd& rows_xyzw, int bones, const std::string& source) {
  if (rows_xyzw.cols() != 4)
    throw InputError(source, "a quaternion pose needs 4 columns [x y z w]; it has " +
                                 std::to_string(rows_xyzw.cols()));
  const long r = rows_xyzw.rows();
  if (bones <= 0 || r == 0 || r % bones != 0)
    throw InputError(source, "has " + std::to_string(r) + " rotations; the skeleton has " + std::to_string(bones) +
                                 " bones (rows must be a positive multiple of the bone count)");
  return static_cast<int>(r / bones);
}

std::vector<Eigen::Quaterniond> pose_frame(const Eigen::MatrixXd& rows_xyzw, int bones, int frame,
                                           std::vector<int>* normalised, const std::string& source) {
  const int frames = pose_frame_count(rows_xyzw, bones, source);
  if (frame < 0 || frame >= frames)
    throw InputError(source, "frame " + std::to_string(frame) + " requested; the pose has " + std::to_string(frames) +
                                 " frames (0-based)");
  std::vector<Eigen::Quaterniond> q(bones);
  for (int b = 0; b < bones; ++b) {
    const long r = static_cast<long>(frame) * bones + b;
    const Eigen::Vector4d v = rows_xyzw.row(r).transpose();
    const double n = v.norm();
    if (!std::isfinite(n))
      throw InputError(source, "row " + std::to_string(r) + " (frame " + std::to_string(frame) + ", bone " +
                                   std::to_string(b) + ") is not a finite quaternion");
    // A zero quaternion is no rotation at all; normalising it would invent one.
    if (n < 1e-12)
      throw InputError(source, "row " + std::to_string(r) + " (frame " + std::to_string(frame) + ", bone " +
                                   std::to_string(b) + ") is a zero quaternion");
    if (std::abs(n - 1.0) > 1e-6 && normalised) normalised->push_back(b);
    q[b] = Eigen::Quaterniond(v(3) / n, v(0) / n, v(1) / n, v(2) / n);  // Eigen's constructor is (w, x, y, z)
  }
  return q;
}

}  // namespace deform
