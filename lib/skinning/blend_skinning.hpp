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
/// Bones that scale or shear take Kavan et al.'s two phases (2008, section "non-rigid
/// transformations"): each transform T_b splits into a scale/shear part about its pivot c_b,
/// P_b(x) = S_b (x - c_b) + c_b with A_b = R_b S_b the polar decomposition of its linear part, and a
/// rigid part C_b(x) = R_b (x - c_b) + T_b(c_b), so that T_b = C_b P_b. Phase one blends the P_b
/// linearly (as LBS) and applies them, phase two blends the dual quaternions of the C_b and applies
/// them to the result. A vertex of one bone gets T_b exactly. With every bone rigid the arithmetic
/// is the rigid one (no phase one).
///
/// @param V           #V by 3 rest positions
/// @param weights     #V rows of (bone, weight), dominant first
/// @param transforms  #B absolute bone transforms
/// @param pivots      optional #B by 3 rest points the bones scale about (their source joints);
///                    null = the origin. Only used by bones that scale.
/// @return            #V by 3
/// @throws InputError for a mirroring or collapsing bone transform (bone_polar)
Eigen::MatrixXd dual_quaternion_skinning(const Eigen::MatrixXd& V, const SparseWeights& weights,
                                         const BoneTransforms& transforms, const Eigen::MatrixXd* pivots = nullptr);

}  // namespace deform
