#pragma once
// Conformal maps by angle prescription (thesis 4.3-4.8): theta on the boundary -> g = i H(theta) =
// Log f' by the Hilbert coordinates (eq. 4.8) at the boundary samples -> f' = exp(g) -> the
// antiderivative's coefficients d by the prefactored least squares (4.7) -> the three global degrees
// of freedom (scale and translation; the rotation is theta's) -> f = C d at the shape's points, one
// complex matrix-vector product. f' = exp(g) never vanishes, so the map has no foldover.
#include <Eigen/Core>
#include <complex>
#include <optional>

#include "conformal/auto_refine.hpp"
#include "conformal/least_squares.hpp"

namespace deform {

/// How f is recovered from f' = exp(g) at the boundary samples.
///  - derivative_fit: the thesis's eq. 4.7, D d closest to f' (co-rank one fixed by a row). Its basis
///    is one order lower than the coordinates' (piecewise linear f' between the log singularities of
///    every vertex), so it converges slowly at corners where f' ~ (z - z_j)^beta: measured on a
///    square mapped to a quadrilateral, 1.4e-2 degrees of edge-direction error at s = 244 and still
///    2.5e-3 at s = 644.
///  - boundary_integral (default): integrate f' along the boundary with the samples' own
///    Gauss-Legendre rule (exact per piece for polynomials of degree < samples), then fit C d to the
///    values f: the same approximation problem as the Dirichlet fit, at the same cost per frame.
enum class AntiderivativeMethod { derivative_fit, boundary_integral };

/// Everything a conformal job needs per frame, as plain matrices (cacheable).
struct ConformalPrecompute {
  RefinedCage refined;                  ///< the refinement chosen (report says how)
  BoundaryQuadrature samples;           ///< the k boundary samples
  Eigen::MatrixXcd hilbert_at_samples;  ///< k by 2p Hilbert coordinates H_i(w_l) of theta (eq. 4.8)
  AntiderivativeMethod method = AntiderivativeMethod::boundary_integral;
  AntiderivativeSystem antiderivative;  ///< the prefactored system (D for 4.7, C for boundary_integral)
  Eigen::MatrixXd integration;          ///< boundary_integral: samples-per-piece square integration matrix
  Eigen::MatrixXcd coords;              ///< m by s generalized Cauchy coordinates at the points
  Eigen::MatrixXcd anchor_coords;       ///< 1 by s at the anchor point (0 rows without one)
  Eigen::MatrixXcd anchor_derivs;       ///< 1 by s derivative coordinates at the anchor point
  Eigen::MatrixXcd vertex_coords;       ///< n by s at the original cage vertices (for fit_cage)
  RefinementReport report;              ///< residual: Hilbert fit of the 2p theta basis functions
};

/// Precompute for a cage, its singular vertices and the points to map.
///
/// @param cage          n vertices, counter-clockwise
/// @param singular      p singular vertex indices (any order; checked, sorted)
/// @param opt           refinement (automatic: fewest functions whose Hilbert residual on the theta
///                      basis meets opt.tolerance)
/// @param points        m points inside the cage or on it (a singular vertex is evaluated just inside)
/// @param anchor_point  the anchor (4.7.1) if the job places the map by one
/// @param method        how f is recovered from f'
/// @throws InputError("", ...) for a point outside the cage; InternalError for a bad singular list
///         (check_singular) or an anchor point not strictly inside the cage (strictly_inside: callers check the job's
///         anchor, naming its field, before they build)
ConformalPrecompute build_conformal(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt,
                                    const Eigen::VectorXcd& points,
                                    const std::optional<std::complex<double>>& anchor_point = std::nullopt,
                                    AntiderivativeMethod method = AntiderivativeMethod::boundary_integral);

/// How the three global degrees of freedom are fixed (4.7.2).
struct Placement {
  enum class Mode { anchor, fit_cage };
  Mode mode = Mode::anchor;
  std::complex<double> target = 0;  ///< anchor: f(anchor point) = target
  double scale = 1;                 ///< anchor: |f'(anchor point)| = scale (> 0)
  Eigen::VectorXcd cage;            ///< fit_cage: n target vertices (cage order): least-squares
                                    ///< scale and translation of the mapped cage vertices onto them
};

/// Coefficients of the frame's map from its angles: f(z) = coords(z) . c.
///
/// @param pre        precompute
/// @param theta      2p angles (see angle_prescription.hpp)
/// @param placement  the global degrees of freedom
/// @param residual   if given: the antiderivative fit's residual (relative arc-length RMS on the
///                   boundary of f' for derivative_fit, of f for boundary_integral)
/// @return           s coefficients; map_points(pre.coords, c) gives the mapped points
/// @throws InternalError for a wrong number of angles, non-finite angles, a non-positive or
///         non-finite scale or target, or a placement the precompute cannot serve (anchor without an
///         anchor point, a target cage of the wrong size): the callers build theta and the placement
///         from a job they have checked, so any of these is a bug
Eigen::VectorXcd conformal_coefficients(const ConformalPrecompute& pre, const Eigen::VectorXd& theta,
                                        const Placement& placement, double* residual = nullptr);

/// |f'| = |D c| at the points of a derivative matrix (generalized_cauchy_d1 at quality points).
///
/// @param derivs  q by s derivative coordinates
/// @param c       s coefficients
/// @return        q moduli
Eigen::VectorXd derivative_modulus(const Eigen::MatrixXcd& derivs, const Eigen::VectorXcd& c);

}  // namespace deform
