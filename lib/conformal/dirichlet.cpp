#include "conformal/dirichlet.hpp"

#include "conformal/generalized_cauchy.hpp"
#include "core/error.hpp"

namespace deform {

DirichletSolution solve_dirichlet(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt,
                                  const std::function<double(std::complex<double>)>& u) {
  BoundarySystem b = build_boundary_system(cage, singular, opt, [&](const RefinedCage&, const BoundaryQuadrature& q) {
    Eigen::MatrixXd d(q.w.size(), 1);
    for (long i = 0; i < q.w.size(); ++i) d(i, 0) = u(q.w[i]);
    if (!d.allFinite()) throw InternalError("solve_dirichlet", "the Dirichlet boundary data is not finite at every boundary sample");
    return d;
  });
  DirichletSolution sol;
  sol.refined = std::move(b.refined);
  sol.coefficients = b.solution.col(0);
  sol.report = b.report;
  return sol;
}

Eigen::VectorXcd dirichlet_holomorphic(const DirichletSolution& sol, const Eigen::VectorXcd& points) {
  return generalized_cauchy(sol.refined, points) * sol.coefficients;
}

Eigen::VectorXd dirichlet_values(const DirichletSolution& sol, const Eigen::VectorXcd& points) {
  return dirichlet_holomorphic(sol, points).real();
}

}  // namespace deform
