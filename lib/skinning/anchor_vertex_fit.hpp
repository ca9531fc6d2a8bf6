#pragma once
// Anchor values fitted in vertex space (thesis 2.4-2.5 with eq. 2.3): the stitched example, not its
// encoded fields, is what a frame shows, so at each example's own pose (where the WPSD weights are
// exactly 0 or 1) the anchor values are refined to minimise the stitched vertices' distance to the
// example. Gauss-Newton on the exp map of eq. 2.4, each step a matrix-free CGLS through the Poisson
// solve and its adjoint with the rig's factor.
#include <Eigen/Core>
#include <vector>

#include "skinning/skeletal_deformer.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

/// Iteration counts of fit_anchor_values_to_vertices.
struct VertexFitOptions {
  int gauss_newton = 3;  ///< outer steps (each re-linearises the exp map)
  int cgls = 20;         ///< CGLS iterations per step (each: one Poisson solve and one adjoint solve)
};

/// What the fit reached.
struct VertexFitResult {
  Eigen::MatrixXd values;   ///< #A by 9 anchor values (the start if no step lowered the error)
  double start_rms = 0;     ///< RMS vertex distance (per-component mean translation removed) of the start
  double rms = 0;           ///< same for `values`
  int steps = 0;            ///< Gauss-Newton steps kept
};

/// The 9 encoded scalars' effect on one face's gradient, linearised (eq. 2.4 decoded):
/// A(d + e) = A(d) + dA + O(|e|^2) with A = exp([r]x) S, dA = exp([r]x) ([J_r(r) e_r]x S + e_S) and
/// J_r the right Jacobian of the exp map. Returns dA for the 9 scalars `e`.
///
/// @param d  9 scalars (EncodedExample layout)
/// @param e  9 scalars
/// @return   3x3
Eigen::Matrix3d decoded_transform_derivative(const double* d, const double* e);

/// Refine one example's anchor values so that the Poisson stitch of its reconstructed fields at its
/// own pose, X(v) = stitch(R(f) A(sum_i u_i(f) v_i)), comes closest to the example in
///   e(v) = | C (X(v) - target) |^2,
/// C removing each connected component's mean translation (the measure of docs/PERFORMANCE.md; the
/// translation left free by eq. 2.3 does not count). Starts from `start` (e.g. the field-space fit)
/// and keeps a step only if it lowers e, so the result is never worse than the start.
/// Deterministic for any thread count.
///
/// @param rig         the Poisson rig (its stitcher's factor serves every solve)
/// @param transforms  #B bone transforms of the example's pose (the pins follow the root's)
/// @param rotations   #F face rotations R(f) of that pose (rig.face_rotations)
/// @param bases       #F rows of (anchor index, u_i(f))
/// @param start       #A by 9 starting anchor values
/// @param target      #V by 3 example vertices
/// @param options     iteration counts
/// @return            the fit
VertexFitResult fit_anchor_values_to_vertices(const SkeletalDeformer& rig, const BoneTransforms& transforms,
                                              const std::vector<Eigen::Matrix3d>& rotations,
                                              const SparseWeights& bases, const Eigen::MatrixXd& start,
                                              const Eigen::MatrixXd& target, const VertexFitOptions& options = {});

/// One example of the batched fit below (the arguments of the single fit, not owned).
struct VertexFitExample {
  const BoneTransforms* transforms;               ///< #B bone transforms of the example's pose
  const std::vector<Eigen::Matrix3d>* rotations;  ///< #F face rotations of that pose
  const Eigen::MatrixXd* start;                   ///< #A by 9 starting anchor values
  const Eigen::MatrixXd* target;                  ///< #V by 3 example vertices
};

/// fit_anchor_values_to_vertices for up to 4 examples at once, each result the same bytes as its
/// single fit: the fits run in lockstep, each with its own iterations and stops, and only their
/// Poisson solves share one sweep of the factor (ldlt_substitute over 3 columns per example, the same
/// operations per column), which is what bounds the fit. Deterministic for any thread count.
///
/// @param rig       the Poisson rig
/// @param examples  1 to 4 examples (the same #A and #V)
/// @param bases     #F rows of (anchor index, u_i(f))
/// @param options   iteration counts
/// @return          one fit per example
std::vector<VertexFitResult> fit_anchor_values_to_vertices(const SkeletalDeformer& rig,
                                                           const std::vector<VertexFitExample>& examples,
                                                           const SparseWeights& bases, const VertexFitOptions& options = {});

}  // namespace deform
