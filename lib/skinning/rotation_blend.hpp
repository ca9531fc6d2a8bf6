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
/// @param weights    #F rows of (bone, weight), dominant bone first (face_fields)
/// @param rotations  #B absolute bone rotations (unit quaternions)
/// @return           #F rotation matrices R(f)
std::vector<Eigen::Matrix3d> blend_rotations(const SparseWeights& weights,
                                             const std::vector<Eigen::Quaterniond>& rotations);

/// The rotation part of each bone transform, as unit quaternions.
///
/// @param transforms  #B absolute rigid transforms
/// @return            #B unit quaternions
std::vector<Eigen::Quaterniond> bone_rotations(const BoneTransforms& transforms);

}  // namespace deform
