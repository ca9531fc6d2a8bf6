#pragma once
// Per-face rotations blended in log-quaternion space relative to the face's dominant bone
// (thesis section 2.3.2): R(f) = R_1 exp( sum_k h_k log(R_1^{-1} R_k) ).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "skinning/skeleton.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Blend the bones' absolute rotations per face. Relative to the dominant bone R_1 the log vectors
/// stay small (away from the log's singularity at pi) and the result does not depend on the
/// skeleton's global orientation; for two bones with weights (t, 1-t) it equals slerp. Never matrix
/// or quaternion averaging: that is linear blend skinning's candy-wrapper collapse.
///
/// A rotation alone cannot say "a full turn": q(360 deg) = q(0). With `unwrapped` hints (rotation-
/// vector poses) each relative log is taken on the branch u(theta + 2 pi n) nearest to the hint
/// difference a_k - a_d, so a bone twisted by 360 deg relative to its neighbour blends through a
/// full turn (thesis Figure 2.6) instead of not at all.
///
/// @param weights    #F rows of (bone, weight), dominant bone first (face_fields)
/// @param rotations  #B absolute bone rotations (unit quaternions)
/// @param unwrapped  optional #B absolute rotation vectors (unwrapped_rotation_vectors); null =
///                   principal branch (angle <= pi), right for quaternion poses
/// @return           #F rotation matrices R(f)
std::vector<Eigen::Matrix3d> blend_rotations(const SparseWeights& weights,
                                             const std::vector<Eigen::Quaterniond>& rotations,
                                             const std::vector<Eigen::Vector3d>* unwrapped = nullptr);

/// Branch hints for blend_rotations from a rotation-vector pose: a_b = a_parent(b) + r_b down the
/// tree (exact for rotations about one axis, where unwrapping matters; only used to pick a branch).
///
/// @param skeleton  #B bones
/// @param rotvecs   #B by 3 relative rotation vectors (radians, unwrapped)
/// @return          #B absolute hint vectors
std::vector<Eigen::Vector3d> unwrapped_rotation_vectors(const Skeleton& skeleton, const Eigen::MatrixXd& rotvecs);

/// log(R) on the branch nearest to `hint`: among u (theta + 2 pi n) the closest to hint.
///
/// @param q     unit quaternion
/// @param hint  3-vector
Eigen::Vector3d rotation_vector_near(const Eigen::Quaterniond& q, const Eigen::Vector3d& hint);

/// The rotation part of each bone transform, as unit quaternions: the linear part itself when it is
/// a rotation (is_rotation), else the R of its polar decomposition A = R S (bone_stretch.hpp).
///
/// @param transforms  #B absolute transforms
/// @throws InputError for a mirroring or collapsing bone (bone_polar)
/// @return            #B unit quaternions
std::vector<Eigen::Quaterniond> bone_rotations(const BoneTransforms& transforms);

}  // namespace deform
