#include "skinning/rotation_keys.hpp"

#include <cmath>

#include "core/error.hpp"

namespace deform {

Eigen::MatrixXd interpolate_rotation_keys(const std::vector<RotationKey>& keys, double frame) {
  if (keys.empty()) throw InternalError("interpolate_rotation_keys", "a keyframed pose needs at least one key");
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].rotvec.cols() != 3 || keys[i].rotvec.rows() != keys[0].rotvec.rows())
      throw InternalError("interpolate_rotation_keys",
                          "key " + std::to_string(i) + " has " + std::to_string(keys[i].rotvec.rows()) + " by " +
                              std::to_string(keys[i].rotvec.cols()) + " rotation vectors; key 0 has " +
                              std::to_string(keys[0].rotvec.rows()) + " by 3");
    if (i > 0 && !(keys[i].frame > keys[i - 1].frame))
      throw InternalError("interpolate_rotation_keys", "key " + std::to_string(i) + " (frame " +
                                                           std::to_string(keys[i].frame) +
                                                           ") does not come after key " + std::to_string(i - 1) +
                                                           " (frame " + std::to_string(keys[i - 1].frame) + ")");
  }
  if (frame <= keys.front().frame) return keys.front().rotvec;
  if (frame >= keys.back().frame) return keys.back().rotvec;
  size_t i = 1;
  while (keys[i].frame < frame) ++i;
  const double t = (frame - keys[i - 1].frame) / (keys[i].frame - keys[i - 1].frame);
  return (1 - t) * keys[i - 1].rotvec + t * keys[i].rotvec;
}

namespace {

/// One channel of every key (rotvec, translation or log_scale), checked to be #B by 3 in all keys.
std::vector<Eigen::MatrixXd> channel(const std::vector<RotationKey>& keys, Eigen::MatrixXd RotationKey::*member,
                                     const char* name) {
  std::vector<Eigen::MatrixXd> values;
  values.reserve(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    const Eigen::MatrixXd& v = keys[i].*member;
    if (v.cols() != 3 || v.rows() != keys[0].rotvec.rows())
      throw InternalError("interpolate_pose_keys", "key " + std::to_string(i) + " has " + std::to_string(v.rows()) +
                                                       " by " + std::to_string(v.cols()) + " " + name + "; key 0 has " +
                                                       std::to_string(keys[0].rotvec.rows()) + " bones");
    values.push_back(v);
  }
  return values;
}

}  // namespace

KeyedPose interpolate_pose_keys(const std::vector<RotationKey>& keys, double frame) {
  if (keys.empty()) throw InternalError("interpolate_pose_keys", "a keyframed pose needs at least one key");
  std::vector<double> frames;
  std::vector<KeyInterpolation> modes;
  bool all_linear = true;
  for (const RotationKey& k : keys) {
    frames.push_back(k.frame);
    modes.push_back(k.interpolation);
    all_linear = all_linear && k.interpolation == KeyInterpolation::kLinear;
  }
  if (all_linear) modes.clear();
  KeyedPose out;
  out.rotvec = interpolate_keyed(frames, channel(keys, &RotationKey::rotvec, "rotation vectors"), modes, frame);
  if (keys[0].translation.size() > 0)
    out.translation = interpolate_keyed(frames, channel(keys, &RotationKey::translation, "translations"), modes, frame);
  if (keys[0].scale.size() > 0) {
    std::vector<Eigen::MatrixXd> scales = channel(keys, &RotationKey::scale, "scales");
    // On a key (weights 1 and zeros) the key's own scales: exp(log s) may differ from s in the last bit.
    const KeyStencil st = key_stencil(frames, modes, frame);
    int only = st.count == 1 ? 0 : -1, ones = 0, others = 0;
    for (int c = 0; c < st.count && st.count > 1; ++c) {
      const double w = st.weight[static_cast<size_t>(c)];
      if (w == 1.0) only = c, ++ones;
      else if (w != 0.0) ++others;
    }
    if (only >= 0 && ones <= 1 && others == 0) {
      out.scale = scales[static_cast<size_t>(st.index[static_cast<size_t>(only)])];
    } else {
      for (Eigen::MatrixXd& m : scales) m = m.array().log().matrix();
      out.scale = interpolate_keyed(frames, scales, modes, frame).array().exp().matrix();
    }
  }
  return out;
}

Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& rotvec) {
  // stableNorm: norm() squares first, so a key of 1e300 degrees gave an infinite angle and a NaN
  // quaternion; the scaled norm keeps every finite vector's angle finite.
  const double angle = rotvec.stableNorm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  // AngleAxis keeps angles beyond pi: q(2*pi) = -1, the same rotation as +1 (double cover).
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotvec / angle));
}

Eigen::Vector3d rotation_vector_from_quaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest branch: angle <= pi
  const double s = q.vec().norm();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  // atan2 is accurate at both small and near-pi angles, unlike acos(w).
  const double angle = 2 * std::atan2(s, q.w());
  return q.vec() * (angle / s);
}

std::vector<Eigen::Quaterniond> quaternions_from_rotation_vectors(const Eigen::MatrixXd& rotvecs) {
  std::vector<Eigen::Quaterniond> q(rotvecs.rows());
  for (long b = 0; b < rotvecs.rows(); ++b) q[b] = quaternion_from_rotation_vector(rotvecs.row(b).transpose());
  return q;
}

}  // namespace deform
