#include "conformal/riemann_map_derivative.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include "conformal/generalized_cauchy.hpp"
#include "core/row_blocked_product.hpp"

namespace deform {
namespace {

/// f_direct' = exp(g) (1 + (z - z0) g') of eq. 4.9's f_direct = (z - z0) exp(g).
Eigen::VectorXcd direct_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  const Eigen::MatrixXcd a(sol.direct_coefficients);
  const Eigen::VectorXcd g = row_blocked_product(generalized_cauchy(sol.direct_refined, points), a).col(0);
  const Eigen::VectorXcd dg = row_blocked_product(generalized_cauchy_d1(sol.direct_refined, points), a).col(0);
  return g.array().exp() * (1.0 + (points.array() - sol.centre) * dg.array());
}

}  // namespace

Eigen::VectorXcd riemann_map_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  if (sol.formula == RiemannFormula::log_derivative) return riemann_derivative(sol, points);
  const Eigen::VectorXcd direct = direct_derivative(sol, points);
  if (sol.formula == RiemannFormula::direct) return direct;
  const Eigen::VectorXd w = riemann_blend_weight(sol, points);
  Eigen::VectorXcd out = direct;
  // f_log' only where the blend uses f_log (w < 1), as riemann_points evaluates f_log only there
  std::vector<Eigen::Index> need;
  for (Eigen::Index i = 0; i < points.size(); ++i)
    if (w[i] < 1) need.push_back(i);
  if (need.empty()) return out;
  Eigen::VectorXcd zs(static_cast<Eigen::Index>(need.size()));
  for (size_t q = 0; q < need.size(); ++q) zs[static_cast<Eigen::Index>(q)] = points[need[q]];
  const Eigen::VectorXcd dl = riemann_derivative(sol, zs);
  for (size_t q = 0; q < need.size(); ++q) {
    const Eigen::Index i = need[q];
    out[i] = w[i] * direct[i] + (1 - w[i]) * dl[static_cast<Eigen::Index>(q)];
  }
  return out;
}

}  // namespace deform
