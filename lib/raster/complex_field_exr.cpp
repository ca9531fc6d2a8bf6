#include "raster/complex_field_exr.hpp"

#include <algorithm>
#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "raster/exr_file.hpp"

namespace deform {

void complex_colour(std::complex<double> z, double scale, float out[3]) {
  double h = std::arg(z) / (2 * kPi);  // (-1/2, 1/2]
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

namespace {
// Piecewise-linear interpolation between control colours at t = 0, 1/(n-1), ..., 1.
void ramp(const float (*stops)[3], int n, double t, float out[3]) {
  t = std::clamp(t, 0.0, 1.0) * (n - 1);
  const int i = std::min(n - 2, static_cast<int>(t));
  const float f = static_cast<float>(t - i);
  for (int c = 0; c < 3; ++c) out[c] = stops[i][c] + f * (stops[i + 1][c] - stops[i][c]);
}

float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

double channel(std::complex<double> z, FieldColours colours) {
  switch (colours) {
    case FieldColours::kReal:
      return z.real();
    case FieldColours::kImag:
      return z.imag();
    default:
      return std::abs(z);
  }
}
}  // namespace

void field_colour(std::complex<double> z, double scale, FieldColours colours, float out[3]) {
  // Moreland (2009) cool-warm end points with a neutral grey middle; viridis sampled at 0, .25, .5, .75, 1.
  static const float cool_warm[3][3] = {
      {0.230f, 0.299f, 0.754f}, {0.865f, 0.865f, 0.865f}, {0.706f, 0.016f, 0.150f}};
  static const float viridis[5][3] = {{0.267f, 0.005f, 0.329f},
                                      {0.229f, 0.322f, 0.545f},
                                      {0.128f, 0.567f, 0.551f},
                                      {0.369f, 0.789f, 0.383f},
                                      {0.993f, 0.906f, 0.144f}};
  if (colours == FieldColours::kDomain) return complex_colour(z, scale, out);
  const double v = scale > 0 ? channel(z, colours) / scale : 0.0;
  if (colours == FieldColours::kAbs)
    ramp(viridis, 5, v, out);
  else
    ramp(cool_warm, 3, 0.5 * (v + 1), out);
}

void write_complex_field_exr(const std::string& path, int width, int height,
                             const std::vector<std::complex<double>>& values,
                             const std::vector<unsigned char>& mask, FieldColours colours) {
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
      mags.push_back(std::abs(channel(values[i], colours)));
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
    field_colour(values[i], scale, colours, p);
    for (int c = 0; c < 3; ++c) p[c] = srgb_to_linear(p[c]);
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
