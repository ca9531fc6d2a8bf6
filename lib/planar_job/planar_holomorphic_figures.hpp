#pragma once
// The per-frame figures of the Cauchy-Green family (cauchy-green, szego, p2p): the exact |g'| range of
// the holomorphic map g = sum_j C_j c_j from first-derivative coordinates at a sample of the shape.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "planar/cage.hpp"

namespace deform {

/// First-derivative Cauchy-Green coordinates (Appendix C) at the shape points off the cage vertices
/// (singular there), at most 20,000 of them spread evenly: the exact |g'| range of the holomorphic
/// map, while folds of the written triangles are counted on every triangle (triangle_quality).
///
/// @param cage    n vertices
/// @param points  m shape points
/// @return        at most 20,000 by n
Eigen::MatrixXcd derivative_sample(const Cage& cage, const Eigen::VectorXcd& points);

/// Sets quality["min_abs_derivative"], quality["max_abs_derivative"]: min and max |D1 c|.
/// @param D1  from derivative_sample; @param c  n Cauchy-Green coefficients
void add_derivative_range(const Eigen::MatrixXcd& D1, const Eigen::VectorXcd& c, nlohmann::json& quality);

/// Sets quality["control_error_mean"], quality["control_error_max"]: |Kc c - target| over the controls.
void add_control_error(const Eigen::MatrixXcd& Kc, const Eigen::VectorXcd& c, const Eigen::VectorXcd& target,
                       nlohmann::json& quality);

}  // namespace deform
