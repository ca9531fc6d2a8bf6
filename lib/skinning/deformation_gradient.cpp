#include "skinning/deformation_gradient.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "core/parallel.hpp"

namespace deform {
namespace {
Eigen::Matrix3d frame(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, long f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d e1 = b - a, e2 = c - a, n = e1.cross(e2);
  Eigen::Matrix3d M;
  M << e1, e2, n / std::sqrt(n.norm());
  return M;
}
}  // namespace

std::vector<Eigen::Matrix3d> deformation_gradients(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed,
                                                   const Eigen::MatrixXi& F) {
  std::vector<Eigen::Matrix3d> T(F.rows());
  parallel_for(F.rows(), 4096, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) T[f] = frame(deformed, F, f) * frame(rest, F, f).inverse();
  });
  return T;
}

}  // namespace deform
