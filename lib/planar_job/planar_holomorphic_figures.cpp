#include "planar_job/planar_holomorphic_figures.hpp"

#include <algorithm>

#include "planar/cauchy_green.hpp"
#include "planar/derivative_sample.hpp"
#include "planar/quality.hpp"

namespace deform {

Eigen::MatrixXcd derivative_sample(const Cage& cage, const Eigen::VectorXcd& z) {
  return cauchy_green_d1(cage, derivative_sample_points(cage, z));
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
