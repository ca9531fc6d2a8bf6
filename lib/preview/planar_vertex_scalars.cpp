// Per-vertex |f'| and conformal distortion of a planar frame (planar_vertex_scalars.hpp).
#include "preview/planar_vertex_scalars.hpp"

#include <cmath>
#include <complex>
#include <limits>

#include "core/error.hpp"

namespace deform {
namespace {

void check_sizes(const char* who, const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F) {
  if (rest.rows() != mapped.rows() || rest.cols() < 2 || mapped.cols() < 2 || (F.rows() > 0 && F.cols() != 3))
    throw InternalError(who, "rest and mapped positions of different sizes, or faces not triangles");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= rest.rows())) throw InternalError(who, "a face names a vertex out of range");
}

/// Per vertex, the rest-area-weighted mean of a per-face value; NaN where the summed weight is 0
/// or where an incident face's value is not finite.
Eigen::VectorXd area_weighted_mean(Eigen::Index vertices, const Eigen::MatrixXi& F, const Eigen::VectorXd& area,
                                   const Eigen::VectorXd& value) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(vertices), weight = Eigen::VectorXd::Zero(vertices);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> bad = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Constant(vertices, false);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (!(area[f] > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      if (!std::isfinite(value[f])) {
        bad[v] = true;
        continue;
      }
      sum[v] += area[f] * value[f];
      weight[v] += area[f];
    }
  }
  Eigen::VectorXd out(vertices);
  for (Eigen::Index v = 0; v < vertices; ++v)
    out[v] = bad[v] || !(weight[v] > 0) ? std::numeric_limits<double>::quiet_NaN() : sum[v] / weight[v];
  return out;
}

}  // namespace

void planar_face_wirtinger(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F,
                           Eigen::VectorXcd& fz, Eigen::VectorXcd& fzbar, Eigen::VectorXd& area) {
  check_sizes("planar_face_wirtinger", rest, mapped, F);
  fz = Eigen::VectorXcd::Zero(F.rows());
  fzbar = Eigen::VectorXcd::Zero(F.rows());
  area = Eigen::VectorXd::Zero(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    // Edge matrices: E's columns the rest edges from corner a, D's the mapped ones; J = D E^-1.
    Eigen::Matrix2d E, D;
    E << rest(b, 0) - rest(a, 0), rest(c, 0) - rest(a, 0), rest(b, 1) - rest(a, 1), rest(c, 1) - rest(a, 1);
    D << mapped(b, 0) - mapped(a, 0), mapped(c, 0) - mapped(a, 0), mapped(b, 1) - mapped(a, 1), mapped(c, 1) - mapped(a, 1);
    const double det = E(0, 0) * E(1, 1) - E(0, 1) * E(1, 0);
    if (!(std::abs(det) > 0) || !std::isfinite(det)) continue;  // a face of zero rest area: no Jacobian
    const Eigen::Matrix2d Einv = (Eigen::Matrix2d() << E(1, 1), -E(0, 1), -E(1, 0), E(0, 0)).finished() / det;
    const Eigen::Matrix2d J = D * Einv;
    fz[f] = 0.5 * std::complex<double>(J(0, 0) + J(1, 1), J(1, 0) - J(0, 1));
    fzbar[f] = 0.5 * std::complex<double>(J(0, 0) - J(1, 1), J(1, 0) + J(0, 1));
    area[f] = 0.5 * std::abs(det);
  }
}

Eigen::VectorXd vertex_abs_derivative(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F) {
  Eigen::VectorXcd fz, fzbar;
  Eigen::VectorXd area;
  planar_face_wirtinger(rest, mapped, F, fz, fzbar, area);
  return area_weighted_mean(rest.rows(), F, area, fz.cwiseAbs());
}

Eigen::VectorXd vertex_conformal_distortion(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F) {
  Eigen::VectorXcd fz, fzbar;
  Eigen::VectorXd area;
  planar_face_wirtinger(rest, mapped, F, fz, fzbar, area);
  Eigen::VectorXd k(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double p = std::abs(fz[f]), q = std::abs(fzbar[f]);
    // Flipped (q > p) or collapsed (q = p, sigma_min = 0): no finite distortion.
    k[f] = p > q ? (p + q) / (p - q) : std::numeric_limits<double>::infinity();
  }
  return area_weighted_mean(rest.rows(), F, area, k);
}

}  // namespace deform
