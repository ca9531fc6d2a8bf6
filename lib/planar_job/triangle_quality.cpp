#include "planar_job/triangle_quality.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace deform {

nlohmann::json triangle_quality(const Eigen::MatrixXd& uv, const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F) {
  nlohmann::json q;
  double dmin = std::numeric_limits<double>::infinity(), dmax = 0, cmax = 1, csum = 0;
  long folds = 0, counted = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Matrix2d S, D;
    S.col(0) = (uv.row(F(f, 1)) - uv.row(F(f, 0))).transpose();
    S.col(1) = (uv.row(F(f, 2)) - uv.row(F(f, 0))).transpose();
    D.col(0) = (xy.row(F(f, 1)) - xy.row(F(f, 0))).transpose();
    D.col(1) = (xy.row(F(f, 2)) - xy.row(F(f, 0))).transpose();
    if (std::abs(S.determinant()) < 1e-14 * S.squaredNorm()) continue;
    const Eigen::Matrix2d J = D * S.inverse();
    const double det = J.determinant();
    const double g = std::copysign(std::sqrt(std::abs(det)), det);
    dmin = std::min(dmin, g);
    dmax = std::max(dmax, g);
    if (det < 0) ++folds;
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
    const double c = sv[1] > 0 ? sv[0] / sv[1] : std::numeric_limits<double>::max();
    cmax = std::max(cmax, c);
    csum += c;
    ++counted;
  }
  q["triangle_scale_min"] = counted ? dmin : 0.0;
  q["triangle_scale_max"] = dmax;
  q["folds"] = folds;
  q["conformal_distortion_max"] = cmax;
  q["conformal_distortion_mean"] = counted ? csum / counted : 1.0;
  return q;
}

}  // namespace deform
