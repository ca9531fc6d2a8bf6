#include "raster/value_image_exr.hpp"

#include <cmath>

#include "core/error.hpp"
#include "raster/exr_file.hpp"

namespace deform {

void write_value_exr(const std::string& path, int width, int height, const std::vector<float>& value,
                     const std::vector<float>& mask) {
  const size_t n = static_cast<size_t>(std::max(0, width)) * static_cast<size_t>(std::max(0, height));
  if (width <= 0 || height <= 0 || value.size() != n || mask.size() != n)
    throw RuntimeFailure("cannot write " + path + ": " + std::to_string(value.size()) + " values and " +
                         std::to_string(mask.size()) + " mask values are not " + std::to_string(width) + "x" +
                         std::to_string(height));
  std::vector<float> px(2 * n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    if (!(mask[i] > 0)) continue;
    if (!std::isfinite(value[i]))
      throw RuntimeFailure("cannot write " + path + ": value at pixel (" + std::to_string(i % width) + ", " +
                           std::to_string(i / width) + ") is not finite");
    px[2 * i] = value[i];
    px[2 * i + 1] = mask[i];
  }
  ExrLayout layout;
  layout.width = layout.display_width = width;
  layout.height = layout.display_height = height;
  layout.half = false;  // data, not a picture: float precision
  layout.channels = {"Y", "mask"};
  write_exr_channels(path, layout, px.data(), 2 * sizeof(float), static_cast<long>(width) * 2 * sizeof(float));
}

}  // namespace deform
