#pragma once
// The affine and rigid variants of moving least squares (Schaefer, McPhail, Warren 2006, sections 2.1
// and 2.3) beside the similarity of mls.hpp (section 2.2): at each point v the best map of the
// variant's class taking the control points p_i to their targets q_i in the weighted least-squares
// sense, weights w_i = |p_i - v|^(-2 alpha). With p* = sum w_i p_i / sum w_i, p^_i = p_i - p* (q*, q^
// alike) and points as row vectors:
//   affine      f_a(v) = (v - p*) (sum_i w_i p^_i^T p^_i)^-1 sum_j w_j p^_j^T q^_j + q*
//   similarity  f_s(v) = q* + (v - p*) N / mu_s,  N = sum_i w_i q^_i conj(p^_i),  mu_s = sum w_i |p^_i|^2
//   rigid       f_r(v) = |v - p*| f->_r / |f->_r| + q*, and f->_r points along (v - p*) N
//               (the similarity's direction), so f_r(v) = q* + (v - p*) N / |N|
// (complex numbers for the plane in the last two). Affine and similarity are linear in the targets:
// f(v) = sum_j M_j(v) q_j with coordinates M_j (real for affine). Rigid is not: it is evaluated
// directly, O(p) per point.
#include <Eigen/Core>
#include <string>

namespace deform {

enum class MlsVariant { kAffine, kSimilarity, kRigid };

/// `"variant"` names: "affine", "similarity", "rigid". @return false for any other name
bool parse_mls_variant(const std::string& name, MlsVariant& variant);
const char* mls_variant_name(MlsVariant variant);

/// MLS affine coordinates M_j(v) = w_j/w* + (v - p*) S^-1 w_j p^_j^T, S = sum_i w_i p^_i^T p^_i, so
/// that f_a(v) = sum_j M_j(v) q_j. Weights relative to the nearest control (as mls_coordinates); at
/// a control point (within 1e-12 of the controls' bounding-box diagonal) the limit M_j = delta_jk.
/// Where S is singular (collinear controls; the job refuses them) the row is w_j/w*.
///
/// @param controls  p >= 3 control points, not all on one line
/// @param points    m evaluation points
/// @param alpha     weight exponent > 0
/// @return          m by p coordinates, real (imaginary parts 0); rows sum to 1 and reproduce their point
/// @throws InternalError for fewer than 2 distinct or non-finite controls, or alpha <= 0
Eigen::MatrixXcd mls_affine_coordinates(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& points,
                                        double alpha = 1);

/// MLS rigid warp f_r(v) = q* + (v - p*) N / |N| (above). Where N = 0 (all targets equal, or a
/// symmetric cancellation) the rotation is undefined: the identity is taken, f_r = q* + (v - p*).
/// At a control point the limit q_k. Parallel over points; the result does not depend on the thread
/// count.
///
/// @param controls  p >= 2 distinct control points
/// @param targets   p targets q_i
/// @param points    m points
/// @param alpha     weight exponent > 0
/// @return          m warped points
/// @throws InternalError as mls_affine_coordinates, and for a target count other than p
Eigen::VectorXcd mls_rigid_warp(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                                const Eigen::VectorXcd& points, double alpha = 1);

/// The variant's warp of the points: mls_warp (similarity), mls_affine_coordinates times the targets
/// (affine) or mls_rigid_warp (rigid). Same parameters as those.
Eigen::VectorXcd mls_variant_warp(MlsVariant variant, const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                                  const Eigen::VectorXcd& points, double alpha = 1);

}  // namespace deform
