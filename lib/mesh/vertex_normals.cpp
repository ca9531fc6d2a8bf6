#include "mesh/vertex_normals.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace deform {

Eigen::MatrixXd vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    // |(b - a) x (c - a)| is twice the face's area: the sum weights each face by its area.
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (len > 0 && std::isfinite(len)) N.row(i) /= len;
    else N.row(i) << 0, 0, 1;
  }
  return N;
}

}  // namespace deform
