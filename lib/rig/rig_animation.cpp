// Sampling a rig's animation (rig_animation.hpp).
#include "rig/rig_animation.hpp"

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"

namespace deform {

int choose_animation(const std::vector<RigAnimation>& animations, const std::string& choice, const std::string& source) {
  if (animations.empty()) throw InputError(source, "the file has no animation");
  if (choice.empty()) return 0;
  const bool digits = choice.find_first_not_of("0123456789") == std::string::npos && choice.size() < 9;
  if (digits) {
    const int i = std::atoi(choice.c_str());
    if (i < static_cast<int>(animations.size())) return i;
  }
  for (size_t i = 0; i < animations.size(); ++i)
    if (animations[i].name == choice) return static_cast<int>(i);
  throw InputError(source, "no animation '" + choice + "'; the file has " + describe_animations(animations));
}

std::string describe_animations(const std::vector<RigAnimation>& animations) {
  if (animations.empty()) return "no animation";
  std::string out;
  for (size_t i = 0; i < animations.size(); ++i) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " (%g s at %g ticks/s)", animations[i].duration_seconds(), animations[i].ticks_per_second);
    out += (i ? ", " : "") + std::to_string(i) + " '" + animations[i].name + "'" + buf;
  }
  return out;
}

int animation_frame_count(const RigAnimation& animation, double fps, const std::string& source) {
  if (!(fps > 0) || !std::isfinite(fps)) throw InternalError("animation_frame_count", "fps must be positive");
  const double d = animation.duration_seconds();
  if (!std::isfinite(d) || d < 0)
    throw InputError(source, "animation '" + animation.name + "' has a duration that is not a finite number of seconds");
  const double n = std::floor(d * fps + 1e-9) + 1;
  if (n > 1e6) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "animation '%s' lasts %g s: %.0f frames at %g fps, more than the 1e6 a job may have",
                  animation.name.c_str(), d, n, fps);
    throw InputError(source, buf);
  }
  return static_cast<int>(n);
}

namespace {

/// One mode per key for key_stencil (empty = all linear, the common case, without allocating more).
std::vector<KeyInterpolation> modes_of(KeyInterpolation mode, size_t k) {
  return mode == KeyInterpolation::kLinear ? std::vector<KeyInterpolation>{} : std::vector<KeyInterpolation>(k, mode);
}

/// Key times as a first and last time (k >= 1).
template <class Keys>
void key_span(const Keys& keys, double& lo, double& hi) {
  if (keys.time.empty()) return;
  lo = std::min(lo, keys.time.front());
  hi = std::max(hi, keys.time.back());
}

/// The glTF spec's cubic Hermite spline (Appendix C, "Cubic Spline Interpolation") at `ticks` on
/// values v with in-tangents a and out-tangents b per tick; held outside the keys (k >= 2).
template <class Tangent>
Tangent gltf_cubic(const std::vector<double>& time, const std::vector<Tangent>& v, const std::vector<Tangent>& a,
                   const std::vector<Tangent>& b, double ticks) {
  const KeyStencil s = key_stencil(time, {}, ticks);  // linear stencil: the segment and its s
  const size_t i = static_cast<size_t>(s.index[0]);
  if (s.count == 1) return v[i];
  const size_t j = static_cast<size_t>(s.index[1]);
  const double u = s.linear_t, u2 = u * u, u3 = u2 * u, d = time[j] - time[i];
  return (2 * u3 - 3 * u2 + 1) * v[i] + d * (u3 - 2 * u2 + u) * b[i] + (-2 * u3 + 3 * u2) * v[j] + d * (u3 - u2) * a[j];
}

}  // namespace

Eigen::Vector3d sample_vector_keys(const RigVectorKeys& keys, double ticks) {
  if (keys.time.size() == 1) return keys.value.front();
  if (!keys.out_tangent.empty())
    return gltf_cubic(keys.time, keys.value, keys.in_tangent, keys.out_tangent, ticks);
  return interpolate_keyed(keys.time, keys.value, modes_of(keys.mode, keys.time.size()), ticks);
}

Eigen::Quaterniond sample_quat_keys(const RigQuatKeys& keys, double ticks) {
  if (keys.time.size() == 1) return keys.value.front();
  if (!keys.out_tangent.empty()) {  // the spline on the raw components, normalised after (glTF spec)
    std::vector<Eigen::Vector4d> c(keys.value.size());
    for (size_t k = 0; k < c.size(); ++k) c[k] = keys.value[k].coeffs();
    const Eigen::Vector4d q = gltf_cubic(keys.time, c, keys.in_tangent, keys.out_tangent, ticks);
    if (!(q.norm() > 1e-12)) throw RuntimeFailure("a glTF CUBICSPLINE rotation passes through the zero quaternion between its keys");
    return Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized();
  }
  const KeyStencil s = key_stencil(keys.time, modes_of(keys.mode, keys.time.size()), ticks);
  const auto& v = keys.value;
  if (s.count == 1) return v[static_cast<size_t>(s.index[0])];
  if (s.linear_t >= 0)  // slerp on the shorter arc, as assimp's aiQuaternion::Interpolate
    return v[static_cast<size_t>(s.index[0])].slerp(s.linear_t, v[static_cast<size_t>(s.index[1])]).normalized();
  // Smooth keys: the Hermite weights on sign-aligned quaternions, renormalised (an approximation of
  // a spherical spline, exact at the keys).
  const Eigen::Quaterniond& q0 = v[static_cast<size_t>(s.index[0])];
  Eigen::Vector4d acc = Eigen::Vector4d::Zero();
  for (int k = 0; k < s.count; ++k) {
    Eigen::Vector4d c = v[static_cast<size_t>(s.index[k])].coeffs();
    if (c.dot(q0.coeffs()) < 0) c = -c;
    acc += s.weight[static_cast<size_t>(k)] * c;
  }
  return Eigen::Quaterniond(acc(3), acc(0), acc(1), acc(2)).normalized();
}

double channel_time(const RigChannel& channel, double ticks) {
  double lo = INFINITY, hi = -INFINITY;
  key_span(channel.position, lo, hi);
  key_span(channel.rotation, lo, hi);
  key_span(channel.scaling, lo, hi);
  if (!(hi > lo)) return ticks;
  const double span = hi - lo;
  if (ticks < lo && channel.pre == RigBehaviour::kRepeat) return hi - std::fmod(lo - ticks, span);
  if (ticks > hi && channel.post == RigBehaviour::kRepeat) return lo + std::fmod(ticks - lo, span);
  return ticks;  // held by the key interpolation, which holds the first and last keys
}

std::vector<Eigen::Affine3d> sample_node_locals(const RigNodes& nodes, const RigAnimation& animation, double seconds) {
  std::vector<Eigen::Affine3d> local = nodes.local;
  const double ticks = seconds * animation.ticks_per_second;
  for (const RigChannel& c : animation.channels) {
    if (c.node < 0 || c.node >= nodes.size()) throw InternalError("sample_node_locals", "channel node out of range");
    const double t = channel_time(c, ticks);
    // The static transform's own components for a component without keys (polar decomposition
    // L = R S of the 3x3 part; the files' node transforms have no shear).
    const Eigen::Affine3d& st = nodes.local[static_cast<size_t>(c.node)];
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity(), S = Eigen::Matrix3d::Identity();
    if (c.position.time.empty() || c.rotation.time.empty() || c.scaling.time.empty()) st.computeRotationScaling(&R, &S);
    const Eigen::Vector3d p = c.position.time.empty() ? Eigen::Vector3d(st.translation()) : sample_vector_keys(c.position, t);
    const Eigen::Quaterniond q = c.rotation.time.empty() ? Eigen::Quaterniond(R) : sample_quat_keys(c.rotation, t);
    const Eigen::Vector3d s = c.scaling.time.empty() ? Eigen::Vector3d(S.diagonal()) : sample_vector_keys(c.scaling, t);
    Eigen::Affine3d L = Eigen::Affine3d::Identity();
    L.linear() = q.normalized().toRotationMatrix() * s.asDiagonal();
    L.translation() = p;
    local[static_cast<size_t>(c.node)] = L;
  }
  return local;
}

}  // namespace deform
