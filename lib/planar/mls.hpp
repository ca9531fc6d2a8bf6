#pragma once
// Moving least squares, similarity version (Schaefer, McPhail, Warren 2006), written as complex
// barycentric coordinates M_i(z) over the control points (thesis Appendix A): g(z) = sum_i M_i(z) q_i.
// The baseline the thesis compares P2P against (section 3.4.2); it ignores the cage.
#include <Eigen/Core>
#include <complex>

namespace deform {

/// MLS similarity coordinates (Appendix A):
///   M_i(z) = w_i/w* (1 - sum_j conj(A_j)/mu) + conj(A_i)/mu,   w_i = |p_i - z|^(-2 alpha),
/// and since sum_j w_j conj(p_j - p*) = 0 the bracket is 1, so M_i = w_i/w* + w_i conj(p^_i)(z - p*)/mu.
/// Evaluated with weights normalized by w* (no overflow near a control). At a control point the
/// weight is infinite; the limit M_i = delta_ik is returned (points within 1e-12 * (controls'
/// bounding-box diagonal) of a control count as on it), so the map interpolates the controls exactly.
///
/// @param controls  p >= 2 distinct control points p_i (anywhere in the plane)
/// @param points    m evaluation points
/// @param alpha     weight exponent > 0 (Schaefer et al. use 1)
/// @return          m by p complex coordinates; rows sum to 1 and reproduce their point
/// @throws InternalError for fewer than 2 distinct or non-finite controls, or alpha <= 0 (the job
///         parser refuses each, naming its field)
Eigen::MatrixXcd mls_coordinates(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& points,
                                 double alpha = 1);

/// Direct MLS similarity warp g(z) (no coordinate matrix: O(p) per point, nothing stored), the fast
/// path for images. One pass over the controls accumulates w*, sum w d, sum w q and sum w q conj(p)
/// (and sum w |d|^2 unless alpha = 1, where it is p) with d = p_i - z, then
///   g = q* - d* (sum w q^ conj(p^)) / mu,   mu = sum w |d|^2 - w* |d*|^2,
///   sum w q^ conj(p^) = sum w q conj(p) - conj(z) sum w q - w* q* conj(d*).
/// Vectorized over blocks of points (AVX2 when the CPU has it), parallel over blocks; the result
/// does not depend on the thread count.
///
/// @param controls  p >= 2 distinct control points
/// @param targets   p target positions q_i
/// @param points    m points
/// @param alpha     weight exponent > 0; alpha = 1 avoids a pow per weight
/// @return          m warped points
/// @throws InternalError as mls_coordinates, and for a target count other than p
Eigen::VectorXcd mls_warp(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                          const Eigen::VectorXcd& points, double alpha = 1);

/// mls_warp over a pixel grid: point (x, y) = origin + (x * spacing, y * spacing) for x < width,
/// y < height, returned row-major (index y * width + x), without building the point list.
Eigen::VectorXcd mls_warp_grid(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                               std::complex<double> origin, double spacing, int width, int height,
                               double alpha = 1);

/// Wirtinger derivatives of the MLS warp at the points, by central differences (step 1e-6 of the
/// controls' scale): f_z = (f_x - i f_y)/2, f_zbar = (f_x + i f_y)/2. Feed to conformal_distortion.
void mls_wirtinger(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                   const Eigen::VectorXcd& points, double alpha, Eigen::VectorXcd& fz, Eigen::VectorXcd& fzbar);

}  // namespace deform
