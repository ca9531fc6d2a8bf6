#include "skinning/weight_colours.hpp"

#include <algorithm>
#include <cmath>

#include "core/colour_map.hpp"
#include "core/error.hpp"

namespace deform {

Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> weight_colours(const Eigen::MatrixXd& W, int bone) {
  if (bone >= W.cols())
    throw InternalError("weight_colours", "bone " + std::to_string(bone) + " of " + std::to_string(W.cols()));
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> rgb(W.rows(), 3);
  auto byte = [](double c) { return static_cast<unsigned char>(std::lround(255.0 * std::clamp(c, 0.0, 1.0))); };
  for (Eigen::Index v = 0; v < W.rows(); ++v) {
    if (bone >= 0) {
      const Rgb8 c = palette_colour(W(v, bone), Palette::kViridis);
      for (int k = 0; k < 3; ++k) rgb(v, k) = c[static_cast<size_t>(k)];
      continue;
    }
    Eigen::Vector3d mix = Eigen::Vector3d::Zero();
    for (Eigen::Index b = 0; b < W.cols(); ++b) mix += W(v, b) * index_colour(static_cast<int>(b)).cast<double>();
    for (int k = 0; k < 3; ++k) rgb(v, k) = byte(mix[k]);
  }
  return rgb;
}

}  // namespace deform
