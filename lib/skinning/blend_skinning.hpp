#pragma once
// Baselines users know, driven by the same harmonic weights: linear blend skinning (SSD, the
// thesis's comparison in Figures 2.2-2.3) and dual quaternion skinning (Kavan et al. 2008).
#include <Eigen/Core>

#include "skinning/skeleton.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Linear blend skinning: v' = sum_k w_k(v) T_k v. Collapses under twist (candy wrapper).
///
/// @param V           #V by 3 rest positions
/// @param weights     #V rows of (bone, weight) (truncate_weights of the vertex fields)
/// @param transforms  #B absolute bone transforms
/// @return            #V by 3
Eigen::MatrixXd linear_blend_skinning(const Eigen::MatrixXd& V, const SparseWeights& weights,
                                      const BoneTransforms& transforms);

/// Dual quaternion skinning: blend unit dual quaternions linearly (signs aligned to the vertex's
/// dominant bone, the double cover), normalise, apply. Bulges at joints, no collapse below 180 deg.
///
/// @param V           #V by 3 rest positions
/// @param weights     #V rows of (bone, weight), dominant first
/// @param transforms  #B absolute bone transforms
/// @return            #V by 3
Eigen::MatrixXd dual_quaternion_skinning(const Eigen::MatrixXd& V, const SparseWeights& weights,
                                         const BoneTransforms& transforms);

}  // namespace deform
