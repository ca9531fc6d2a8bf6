// Mesh-only per-vertex scalars (vertex_scalars.hpp).
#include "preview/vertex_scalars.hpp"

#include <cmath>

#include "core/error.hpp"

namespace deform {

Eigen::VectorXd vertex_distance(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W) {
  if (V.rows() != W.rows() || V.cols() != W.cols()) throw InternalError("vertex_distance", "meshes of different sizes");
  return (V - W).rowwise().norm();
}

Eigen::VectorXd vertex_edge_length_ratio(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed, const Eigen::MatrixXi& F) {
  if (rest.rows() != deformed.rows()) throw InternalError("vertex_edge_length_ratio", "meshes of different sizes");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(rest.rows());
  Eigen::VectorXi count = Eigen::VectorXi::Zero(rest.rows());
  // Every face adds each of its edges to both ends (an interior edge twice: its weight is even).
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      const double r = (rest.row(a) - rest.row(b)).norm();
      if (!(r > 0)) continue;
      const double ratio = (deformed.row(a) - deformed.row(b)).norm() / r;
      sum[a] += ratio;
      sum[b] += ratio;
      ++count[a];
      ++count[b];
    }
  Eigen::VectorXd out(rest.rows());
  for (Eigen::Index v = 0; v < out.size(); ++v) out[v] = count[v] > 0 ? sum[v] / count[v] : std::nan("");
  return out;
}

}  // namespace deform
