#include "planar/p2p.hpp"

#include <Eigen/QR>
#include <cmath>

#include "planar/boundary_samples.hpp"
#include "planar/cauchy_green.hpp"

namespace deform {

Eigen::MatrixXcd p2p_matrix(const Cage& cage, const Eigen::VectorXcd& controls, double lambda, double per_edge) {
  const long n = cage.z.size(), p = controls.size();
  const BoundarySamples s = sample_boundary(cage, per_edge);
  const long k = s.w.size();
  // The smoothness rows use the midpoint samples only, never vertices, where C'' is singular.
  const double L = cage_scale(cage);
  const Eigen::VectorXd weight = (lambda * std::pow(L, 1.5)) * s.length.cwiseSqrt();
  Eigen::MatrixXcd A(p + k, n);
  A.topRows(p) = cauchy_green(cage, controls);
  A.bottomRows(k) = weight.asDiagonal() * cauchy_green_d2(cage, s.w);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd> cod(A);
  Eigen::MatrixXcd E = Eigen::MatrixXcd::Zero(p + k, p);
  E.topRows(p).setIdentity();
  return cod.solve(E);
}

}  // namespace deform
