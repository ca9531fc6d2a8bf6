#include "raster/complex_field_exr.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "raster/exr_file.hpp"

namespace deform {

void complex_colour(std::complex<double> z, double scale, float out[3]) {
  const double pi = 3.14159265358979323846;
  double h = std::arg(z) / (2 * pi);  // (-1/2, 1/2]
  if (h < 0) h += 1;
  const double v = scale > 0 ? std::min(1.0, std::abs(z) / scale) : 0.0;
  // HSV -> RGB with S = 1.
  const double h6 = h * 6;
  const int sector = static_cast<int>(std::floor(h6)) % 6;
  const double f = h6 - std::floor(h6);
  const double up = v * f, down = v * (1 - f);
  double r, g, b;
  switch (sector) {
    case 0:
      r = v, g = up, b = 0;
      break;
    case 1:
      r = down, g = v, b = 0;
      break;
    case 2:
      r = 0, g = v, b = up;
      break;
    case 3:
      r = 0, g = down, b = v;
      break;
    case 4:
      r = up, g = 0, b = v;
      break;
    default:
      r = v, g = 0, b = down;
      break;
  }
  out[0] = static_cast<float>(r), out[1] = static_cast<float>(g), out[2] = static_cast<float>(b);
}

void write_complex_field_exr(const std::string& path, int width, int height,
                             const std::vector<std::complex<double>>& values,
                             const std::vector<unsigned char>& mask) {
  const size_t n = static_cast<size_t>(std::max(0, width)) * std::max(0, height);
  if (width <= 0 || height <= 0 || values.size() != n || mask.size() != n)
    throw RuntimeFailure("cannot write " + path + ": field of " + std::to_string(values.size()) +
                         " values and " + std::to_string(mask.size()) + " mask flags is not " +
                         std::to_string(width) + "x" + std::to_string(height));
  std::vector<double> mags;
  for (size_t i = 0; i < n; ++i)
    if (mask[i]) {
      if (!std::isfinite(values[i].real()) || !std::isfinite(values[i].imag()))
        throw RuntimeFailure("cannot write " + path + ": value at pixel (" + std::to_string(i % width) +
                             ", " + std::to_string(i / width) + ") is not finite");
      mags.push_back(std::abs(values[i]));
    }
  double scale = 0;
  if (!mags.empty()) {
    const size_t k = std::min(mags.size() - 1, static_cast<size_t>(0.99 * (mags.size() - 1) + 0.5));
    std::nth_element(mags.begin(), mags.begin() + k, mags.end());
    scale = mags[k];
  }
  std::vector<float> px(n * 7, 0.0f);  // R G B A re im abs
  for (size_t i = 0; i < n; ++i) {
    if (!mask[i]) continue;
    float* p = px.data() + i * 7;
    complex_colour(values[i], scale, p);
    p[3] = 1;
    p[4] = static_cast<float>(values[i].real());
    p[5] = static_cast<float>(values[i].imag());
    p[6] = static_cast<float>(std::abs(values[i]));
  }
  ExrLayout layout;
  layout.width = layout.display_width = width;
  layout.height = layout.display_height = height;
  layout.half = false;  // the values are data, not a picture: keep float precision
  layout.channels = {"R", "G", "B", "A", "re", "im", "abs"};
  layout.alpha_channel = 3;
  write_exr_channels(path, layout, px.data(), 7 * sizeof(float),
                     static_cast<long>(width) * 7 * sizeof(float));
}

}  // namespace deform
