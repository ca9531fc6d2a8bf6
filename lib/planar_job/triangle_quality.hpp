#pragma once
// Quality figures of the piecewise-linear map a planar frame writes (its triangles), for report.json:
// folds and distortion as the rasterizer sees them, for every method alike (MLS included).
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace deform {

/// Per-triangle figures of the affine map J taking each source triangle to its mapped triangle.
///
/// @param uv  #V by 2 source positions of the shape's vertices
/// @param xy  #V by 2 mapped positions
/// @param F   #F by 3 triangles
/// @return  {"triangle_scale_min", "triangle_scale_max"}: sqrt(|det J|) signed by det J (a negative
///          minimum is a fold); {"folds"}: triangles with det J < 0;
///          {"conformal_distortion_max", "conformal_distortion_mean"}: sigma_1 / sigma_2 of J
///          (1 for a similarity; the piecewise-linear sampling of a conformal map is close to 1)
nlohmann::json triangle_quality(const Eigen::MatrixXd& uv, const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F);

}  // namespace deform
