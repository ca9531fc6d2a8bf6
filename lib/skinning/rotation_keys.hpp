#pragma once
// Keyframed poses as rotation vectors (axis * angle): unlike quaternions they express turns beyond
// 180 degrees per key, so the 360-degree bend of thesis Figure 2.6 is a pose (docs/DESIGN.md section 2).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace deform {

/// One key: a frame number and a relative rotation vector per bone, in RADIANS (the job layer
/// converts its degrees).
struct RotationKey {
  double frame = 0;
  Eigen::MatrixXd rotvec;  ///< #B by 3 axis * angle, relative to the parent bone
};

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
