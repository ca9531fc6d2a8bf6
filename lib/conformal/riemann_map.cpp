#include "conformal/riemann_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "conformal/generalized_cauchy.hpp"
#include "core/error.hpp"
#include "core/row_blocked_product.hpp"

namespace deform {

RiemannSolution solve_riemann(const Cage& cage, std::complex<double> centre, const RefineOptions& opt) {
  // strictly inside: away from the boundary by more than the coincidence tolerance
  const long n = cage.z.size();
  double dist = 1e300;
  for (long j = 0; j < n; ++j) {
    const std::complex<double> a = cage.z[j], b = cage.z[(j + 1) % n];
    const double t = std::clamp(std::real((centre - a) / (b - a)), 0.0, 1.0);
    dist = std::min(dist, std::abs(centre - (a + t * (b - a))));
  }
  Eigen::VectorXcd c1(1);
  c1[0] = centre;
  if (!std::isfinite(centre.real()) || !std::isfinite(centre.imag()) || !inside_cage(cage, c1)[0] ||
      dist <= 1e-9 * cage_scale(cage)) {
    std::ostringstream m;
    m.precision(10);
    m << "the Riemann map's centre (" << centre.real() << ", " << centre.imag() << ") is not strictly inside the cage";
    throw InputError("", m.str());
  }
  BoundarySystem b = build_boundary_system(cage, Eigen::VectorXi(), opt, [&](const RefinedCage&, const BoundaryQuadrature& q) {
    Eigen::MatrixXd u(q.w.size(), 1);
    for (long i = 0; i < q.w.size(); ++i) u(i, 0) = -std::log(std::abs(q.w[i] - centre));
    return u;
  });
  RiemannSolution sol;
  sol.refined = std::move(b.refined);
  sol.centre = centre;
  sol.coefficients = b.solution.col(0);
  sol.report = b.report;
  // fix the rotation: Im g(z0) = 0 makes f'(z0) = exp(u(z0)) real positive (constant reproduction)
  const std::complex<double> g0 = (generalized_cauchy(sol.refined, c1) * sol.coefficients)[0];
  sol.coefficients.array() -= std::complex<double>(0, g0.imag());
  return sol;
}

Eigen::VectorXcd riemann_from_coords(const RiemannSolution& sol, const Eigen::MatrixXcd& coords,
                                     const Eigen::VectorXcd& points) {
  // in fixed row blocks: a point's value does not depend on which points are evaluated with it
  const Eigen::VectorXcd g = row_blocked_product(coords, Eigen::MatrixXcd(sol.coefficients)).col(0);
  return (points.array() - sol.centre) * g.array().exp();
}

Eigen::VectorXcd riemann_points(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  return riemann_from_coords(sol, generalized_cauchy(sol.refined, points), points);
}

}  // namespace deform
