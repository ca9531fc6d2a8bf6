#include "conformal/harmonic_coordinates.hpp"

#include "conformal/generalized_cauchy.hpp"
#include "core/row_blocked_product.hpp"

namespace deform {

HarmonicPrecompute harmonic_coordinates(const Cage& cage, const RefineOptions& opt, const Eigen::VectorXcd& points) {
  // hats are continuous: no singular vertex is needed; corners are handled by grading
  BoundarySystem b = build_boundary_system(cage, Eigen::VectorXi(), opt,
                                           [&](const RefinedCage& rc, const BoundaryQuadrature& q) {
                                             return hat_sampling(cage, rc, q);
                                           });
  HarmonicPrecompute pre;
  pre.refined = std::move(b.refined);
  pre.hilbert = std::move(b.solution);
  pre.report = b.report;
  pre.weights = harmonic_weights_at(pre, points);
  return pre;
}

Eigen::MatrixXd harmonic_weights_at(const HarmonicPrecompute& pre, const Eigen::VectorXcd& points) {
  // in fixed row blocks: a point's weights do not depend on which points are evaluated with it
  return row_blocked_product(generalized_cauchy(pre.refined, points), pre.hilbert).real();
}

}  // namespace deform
