#pragma once
// The Riemann map of the cage interior onto the unit disk (thesis 4.10, eq. 4.9):
// f(z) = (z - z0) exp(u(z) + i v(z)), u harmonic with u = -log|w - z0| on the boundary, v its
// conjugate from the Hilbert coefficients; |f| = 1 on the boundary, f(z0) = 0.
#include <Eigen/Core>
#include <complex>

#include "conformal/auto_refine.hpp"

namespace deform {

/// The solved map: evaluate with riemann_points or with coords * coefficients (see below).
struct RiemannSolution {
  RefinedCage refined;
  std::complex<double> centre;
  Eigen::VectorXcd coefficients;  ///< s: g = u + i v = C(z) coefficients, normalised so Im g(z0) = 0
  RefinementReport report;
};

/// Solve for the Riemann map with f(centre) = 0 and f'(centre) real positive.
///
/// @param cage    n vertices, counter-clockwise
/// @param centre  z0, strictly inside the cage
/// @param opt     refinement (automatic: chosen by the boundary residual of -log|w - z0|)
/// @throws InputError("", ...) if the centre is outside the cage or on its boundary
RiemannSolution solve_riemann(const Cage& cage, std::complex<double> centre, const RefineOptions& opt);

/// f at m points inside the cage or on it (on the boundary |f| = 1 up to the fit's residual).
Eigen::VectorXcd riemann_points(const RiemannSolution& sol, const Eigen::VectorXcd& points);

/// f from precomputed coordinates: (points - z0) * exp(coords * coefficients).
///
/// @param coords  m by s generalized_cauchy(sol.refined, points) (cacheable)
/// @param points  the m points the coordinates were evaluated at
Eigen::VectorXcd riemann_from_coords(const RiemannSolution& sol, const Eigen::MatrixXcd& coords,
                                     const Eigen::VectorXcd& points);

}  // namespace deform
