#pragma once
// The Dirichlet problem and harmonic conjugate by Cauchy coordinates (thesis 4.5.1, 4.5.2): the
// harmonic extension of boundary data u is Re(sum_c C_c(z) f_c), its conjugate the imaginary part.
#include <Eigen/Core>
#include <complex>
#include <functional>

#include "conformal/auto_refine.hpp"

namespace deform {

/// The solved problem: evaluate with dirichlet_values / dirichlet_holomorphic.
struct DirichletSolution {
  RefinedCage refined;
  Eigen::VectorXcd coefficients;  ///< s Hilbert coefficients f
  RefinementReport report;
};

/// Solve the Dirichlet problem for boundary data u(w).
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p vertices where the basis may jump (data with jumps there; none for continuous data)
/// @param opt       refinement (automatic: chosen by the boundary residual of this u)
/// @param u         boundary data, evaluated at the samples (finite)
/// @throws InternalError for a bad singular list (check_singular) or non-finite data
DirichletSolution solve_dirichlet(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt,
                                  const std::function<double(std::complex<double>)>& u);

/// The holomorphic function g = u + i v (v the harmonic conjugate, up to a constant) at m points.
Eigen::VectorXcd dirichlet_holomorphic(const DirichletSolution& sol, const Eigen::VectorXcd& points);

/// The harmonic extension u at m points (Re of dirichlet_holomorphic).
Eigen::VectorXd dirichlet_values(const DirichletSolution& sol, const Eigen::VectorXcd& points);

}  // namespace deform
