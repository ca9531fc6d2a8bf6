#pragma once
// Harmonic coordinates (Joshi et al. 2007) as the real parts of Hilbert coordinates (thesis 4.9): the
// i-th coordinate is the harmonic extension of the hat function of cage vertex i, computed by the
// Dirichlet least squares (4.6) with one data column per vertex; harmonic in the continuous sense, with
// the Lagrange property on the cage (up to the fit's residual). The map sum_i h_i(z) Q_i interpolates
// the target cage Q but is not conformal (it may shear).
#include <Eigen/Core>

#include "conformal/auto_refine.hpp"

namespace deform {

struct HarmonicPrecompute {
  RefinedCage refined;
  Eigen::MatrixXcd hilbert;   ///< s by n: Hilbert coefficients of the n hat functions
  Eigen::MatrixXd weights;    ///< m by n harmonic coordinates at the points
  RefinementReport report;
};

/// Harmonic coordinates of a cage at m points.
///
/// @param cage    n vertices, counter-clockwise
/// @param opt     refinement (automatic: fewest functions whose residual over the n hats meets
///                opt.tolerance)
/// @param points  m points inside the cage or on it
/// @return        weights m by n: rows sum to 1, reproduce the point (sum_i h_i z_i = z), >= -residual
/// @throws InputError("", ...) for a point outside the cage
HarmonicPrecompute harmonic_coordinates(const Cage& cage, const RefineOptions& opt, const Eigen::VectorXcd& points);

/// Harmonic coordinates of the same cage at other points.
///
/// @return  m by n
Eigen::MatrixXd harmonic_weights_at(const HarmonicPrecompute& pre, const Eigen::VectorXcd& points);

}  // namespace deform
