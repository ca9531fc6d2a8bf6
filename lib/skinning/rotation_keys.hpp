#pragma once
// Keyframed poses as rotation vectors (axis * angle): unlike quaternions they express turns beyond
// 180 degrees per key, so the 360-degree bend of thesis Figure 2.6 is a pose (docs/DESIGN.md section 2).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/key_interpolation.hpp"

namespace deform {

/// One key: a frame number and a relative rotation vector per bone, in RADIANS (the job layer
/// converts its degrees).
struct RotationKey {
  double frame = 0;
  Eigen::MatrixXd rotvec;  ///< #B by 3 axis * angle, relative to the parent bone
  /// #B by 3 local translations (in the parent's frame, mesh units); empty in every key or in none
  Eigen::MatrixXd translation;
  /// #B by 3 positive local per-axis scales; empty in every key or in none
  Eigen::MatrixXd scale;
  /// Mode of the segment leaving this key (key_interpolation.hpp)
  KeyInterpolation interpolation = KeyInterpolation::kLinear;
};

/// A keyed pose evaluated at one frame.
struct KeyedPose {
  Eigen::MatrixXd rotvec;       ///< #B by 3 relative rotation vectors (radians, unwrapped)
  Eigen::MatrixXd translation;  ///< #B by 3 local translations, or empty when the keys have none
  Eigen::MatrixXd scale;        ///< #B by 3 local scales (exp of the interpolated logs; a key's own on its frame), or empty
};

/// Rotation, translation and scale keys at `frame`, each key's segment in its own mode (linear,
/// step, smooth: interpolate_keyed). Rotation vectors are interpolated as vectors, so unwrapped (a
/// key of 360 degrees is a full turn); translations likewise; scales in log space (a geometric
/// mean halfway, never through zero; on a key's frame and where a step holds, the key's scale
/// itself). All keys linear gives interpolate_rotation_keys's rotation
/// vectors to the bit.
///
/// @param keys   keys sorted by strictly increasing frame, each #B by 3 (translation and scale
///               empty in all or none; scales positive)
/// @param frame  frame to evaluate
/// @throws InternalError for no keys, keys out of order or of different shapes
KeyedPose interpolate_pose_keys(const std::vector<RotationKey>& keys, double frame);

/// Rotation vectors at `frame`, interpolated linearly per bone between the surrounding keys and
/// held constant before the first and after the last key. Linear in the vector, NOT shortest-path:
/// a key at 0 and a key at 2*pi about one axis pass through pi halfway (unwrapped).
///
/// @param keys   keys sorted by strictly increasing frame, each #B by 3
/// @param frame  frame to evaluate
/// @return       #B by 3 rotation vectors
/// @throws InternalError for no keys, keys out of order, or keys with different bone counts (the
///         job parser refuses such keys, so these are bugs)
Eigen::MatrixXd interpolate_rotation_keys(const std::vector<RotationKey>& keys, double frame);

/// Quaternion of a rotation vector (exp map); the zero vector gives the identity.
///
/// @param rotvec  3 axis * angle (radians)
Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& rotvec);

/// Rotation vector of a quaternion (log map), on the shortest branch: angle in [0, pi].
///
/// @param q  unit quaternion
Eigen::Vector3d rotation_vector_from_quaternion(const Eigen::Quaterniond& q);

/// Per-bone quaternions of #B rotation vectors, ready for forward_kinematics.
///
/// @param rotvecs  #B by 3 axis * angle (radians)
std::vector<Eigen::Quaterniond> quaternions_from_rotation_vectors(const Eigen::MatrixXd& rotvecs);

}  // namespace deform
