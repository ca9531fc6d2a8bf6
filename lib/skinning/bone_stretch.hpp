#pragma once
// Poses beyond rotation (thesis section 2.3.2 allows arbitrary joint transforms through a polar
// decomposition): a bone's linear part A = R S splits into a rotation R, blended per face in
// log-quaternion space as before (rotation_blend.hpp), and a symmetric positive stretch S in the
// rest frame, blended per face in log space: S(f) = exp( sum_k h_k log S_k / sum_k h_k ), with the
// same face weights h. The face's transform is then R(f) S(f). Rigid bones (S = I to 1e-12) take no
// decomposition at all, so rotation-only poses keep their exact arithmetic.
#include <Eigen/Core>
#include <vector>

#include "skinning/skeleton.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Whether a linear part is a rotation: |A^T A - I| <= 1e-12 entrywise and det A > 0. Rotation-only
/// forward kinematics gives ~1e-15; scales other than 1 +- 1e-12 are stretch.
///
/// @param A  3x3 linear part of a bone transform
bool is_rotation(const Eigen::Matrix3d& A);

/// Right polar decomposition A = R S of a bone's linear part: R a rotation, S = sqrt(A^T A)
/// symmetric positive definite (polar_decomposition of example_encoding.hpp, by SVD).
///
/// @param A  3x3 with det A > 0 and finite entries
/// @param R  out: 3x3 rotation
/// @param S  out: 3x3 symmetric positive definite
/// @throws InputError if A is not finite or det A <= 0 (a mirroring or collapsing bone: its
///         rotation is not defined)
void bone_polar(const Eigen::Matrix3d& A, Eigen::Matrix3d& R, Eigen::Matrix3d& S);

/// Matrix logarithm of a symmetric positive definite matrix: V diag(log lambda) V^T.
///
/// @param S  3x3 symmetric positive definite
/// @return   3x3 symmetric
Eigen::Matrix3d log_spd(const Eigen::Matrix3d& S);

/// Matrix exponential of a symmetric matrix (symmetric positive definite), by scaling and squaring
/// of its Taylor series: a few terms for the tiny log-stretches of float bone matrices; for |L| > 64
/// (max row sum), by exp_symmetric_eigen.
///
/// @param L  3x3 symmetric
/// @return   3x3 symmetric positive definite
Eigen::Matrix3d exp_symmetric(const Eigen::Matrix3d& L);

/// The same exponential through the eigen-decomposition L = V diag(lambda) V^T: V diag(exp lambda) V^T
/// (the independent route the tests compare exp_symmetric with).
///
/// @param L  3x3 symmetric
/// @return   3x3 symmetric positive definite
Eigen::Matrix3d exp_symmetric_eigen(const Eigen::Matrix3d& L);

/// The stretch of every bone, in the rest frame, or nothing when every bone is rigid.
struct BoneStretches {
  std::vector<Eigen::Matrix3d> stretch;      ///< #B S_b (identity for rigid bones); empty if all rigid
  std::vector<Eigen::Matrix3d> log_stretch;  ///< #B log S_b (zero for rigid bones); empty if all rigid
  bool rigid() const { return stretch.empty(); }
};

/// Polar stretches of a pose's bones (bone_polar of each linear part that is not a rotation).
///
/// @param transforms  #B absolute bone transforms
/// @throws InputError for a mirroring or collapsing bone (bone_polar)
BoneStretches bone_stretches(const BoneTransforms& transforms);

/// Per-face stretch blended in log space with the face weights: S(f) = exp( sum_k h_k log S_k /
/// sum_k h_k ), S_d itself for a face of one bone, the identity for a face of none.
///
/// @param weights    #F rows of (bone, weight), dominant first (face_fields)
/// @param stretches  bone_stretches of the pose, not rigid()
/// @return           #F symmetric positive definite 3x3
std::vector<Eigen::Matrix3d> blend_stretches(const SparseWeights& weights, const BoneStretches& stretches);

}  // namespace deform
