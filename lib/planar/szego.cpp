#include "planar/szego.hpp"

#include <Eigen/QR>

#include "planar/boundary_samples.hpp"
#include "planar/cauchy_green.hpp"

namespace deform {

Eigen::MatrixXcd szego_matrix(const Cage& cage, double per_edge) {
  const BoundarySamples s = sample_boundary(cage, per_edge);
  const Eigen::VectorXd sw = s.length.cwiseSqrt();
  const Eigen::MatrixXcd C = sw.asDiagonal() * cauchy_green(cage, s.w);  // boundary limits, App. B
  const Eigen::MatrixXcd H = sw.asDiagonal() * Eigen::MatrixXd(s.H).cast<std::complex<double>>();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXcd> cod(C);
  return cod.solve(H);
}

}  // namespace deform
