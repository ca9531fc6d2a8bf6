#include "planar_job/planar_holomorphic_figures.hpp"

#include <algorithm>

#include "planar/cauchy_green.hpp"
#include "planar/quality.hpp"

namespace deform {
namespace {
constexpr Eigen::Index kDerivativeSamples = 20000;
}  // namespace

Eigen::MatrixXcd derivative_sample(const Cage& cage, const Eigen::VectorXcd& z) {
  const Eigen::VectorXi off = points_off_vertices(cage, z);
  const Eigen::Index stride = std::max<Eigen::Index>(1, (off.size() + kDerivativeSamples - 1) / kDerivativeSamples);
  Eigen::VectorXcd zo((off.size() + stride - 1) / stride);
  for (Eigen::Index i = 0; i < zo.size(); ++i) zo[i] = z[off[i * stride]];
  return cauchy_green_d1(cage, zo);
}

void add_derivative_range(const Eigen::MatrixXcd& D1, const Eigen::VectorXcd& c, nlohmann::json& quality) {
  if (D1.size() == 0) return;
  const DerivativeRange dr = derivative_range(D1, c);
  quality["min_abs_derivative"] = dr.min;
  quality["max_abs_derivative"] = dr.max;
}

void add_control_error(const Eigen::MatrixXcd& Kc, const Eigen::VectorXcd& c, const Eigen::VectorXcd& target,
                       nlohmann::json& quality) {
  const Eigen::ArrayXd d = (Kc * c - target).array().abs();
  quality["control_error_mean"] = d.mean();
  quality["control_error_max"] = d.maxCoeff();
}

}  // namespace deform
