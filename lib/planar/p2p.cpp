#include "planar/p2p.hpp"

#include <Eigen/QR>
#include <cmath>

#include "planar/boundary_samples.hpp"
#include "planar/cauchy_green.hpp"

namespace deform {

Eigen::MatrixXcd p2p_matrix(const Cage& cage, const Eigen::VectorXcd& controls, double lambda, double per_edge) {
  return p2p_matrix(cage, controls, Eigen::VectorXcd(), 1.0, lambda, per_edge);
}

Eigen::MatrixXcd p2p_matrix(const Cage& cage, const Eigen::VectorXcd& controls,
                            const Eigen::VectorXcd& derivative_points, double derivative_weight, double lambda,
                            double per_edge) {
  const long n = cage.z.size(), p = controls.size(), m = derivative_points.size();
  const BoundarySamples s = sample_boundary(cage, per_edge);
  const long k = s.w.size();
  // The smoothness rows use the midpoint samples only, never vertices, where C'' is singular.
  const double L = cage_scale(cage);
  const Eigen::VectorXd weight = (lambda * std::pow(L, 1.5)) * s.length.cwiseSqrt();
  const double mu = derivative_weight * L;  // a miss of 1 in g' counts like one of mu px in g
  Eigen::MatrixXcd A(p + m + k, n);
  A.topRows(p) = cauchy_green(cage, controls);
  if (m > 0) A.middleRows(p, m) = mu * cauchy_green_d1(cage, derivative_points);
  A.bottomRows(k) = weight.asDiagonal() * cauchy_green_d2(cage, s.w);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd> cod(A);
  Eigen::MatrixXcd E = Eigen::MatrixXcd::Zero(p + m + k, p + m);
  E.topLeftCorner(p, p).setIdentity();
  if (m > 0) E.block(p, p, m, m) = Eigen::MatrixXcd::Identity(m, m) * mu;
  return cod.solve(E);
}

}  // namespace deform
