#include "skinning/deformation_quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

namespace deform {

double signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double vol = 0;
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    vol += a.dot(b.cross(c));
  }
  return vol / 6.0;
}

double min_edge_length_ratio(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed, const Eigen::MatrixXi& F) {
  double r = std::numeric_limits<double>::infinity();
  for (long f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int i = F(f, c), j = F(f, (c + 1) % 3);
      const double l0 = (rest.row(i) - rest.row(j)).norm();
      if (l0 > 0) r = std::min(r, (deformed.row(i) - deformed.row(j)).norm() / l0);
    }
  return r;
}

}  // namespace deform
