#include "core/colour_map.hpp"

#include <algorithm>
#include <cmath>

namespace deform {

namespace {

// Nine stops of each palette at t = 0, 1/8, ..., 1, in 8-bit sRGB. Viridis: matplotlib's colour map
// sampled at nine points (#440154 ... #fde725); diverging: a symmetric blue-white-red ramp.
constexpr float kViridis[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                  {39, 173, 129}, {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
constexpr float kDiverging[9][3] = {{59, 76, 192},   {104, 137, 238}, {154, 187, 255}, {201, 216, 239},
                                    {242, 242, 242}, {244, 203, 182}, {247, 155, 123}, {226, 100, 77},
                                    {180, 4, 38}};

}  // namespace

bool parse_palette(const std::string& name, Palette& out) {
  if (name == "viridis") {
    out = Palette::kViridis;
    return true;
  }
  if (name == "diverging") {
    out = Palette::kDiverging;
    return true;
  }
  return false;
}

Eigen::Vector3f palette_colour_float(double t, Palette palette) {
  if (std::isnan(t)) return Eigen::Vector3f::Constant(128.0f / 255.0f);
  const auto& stops = palette == Palette::kViridis ? kViridis : kDiverging;
  const double s = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(s));
  const float f = static_cast<float>(s - i);
  Eigen::Vector3f c;
  // Rounded to 8 bits so that the float and the 8-bit colour agree exactly.
  for (int k = 0; k < 3; ++k) c[k] = std::round((1 - f) * stops[i][k] + f * stops[i + 1][k]) / 255.0f;
  return c;
}

Rgb8 palette_colour(double t, Palette palette) {
  const Eigen::Vector3f c = palette_colour_float(t, palette);
  return {static_cast<std::uint8_t>(std::lround(c[0] * 255.0f)), static_cast<std::uint8_t>(std::lround(c[1] * 255.0f)),
          static_cast<std::uint8_t>(std::lround(c[2] * 255.0f))};
}

Eigen::Vector3f index_colour(int index) {
  // Golden-angle hue steps: consecutive indices land far apart on the hue circle.
  const double hue = std::fmod(std::max(index, 0) * 0.618033988749895, 1.0) * 6.0;
  const double v = 0.95, s = 0.75, c = v * s;
  const double x = c * (1 - std::fabs(std::fmod(hue, 2.0) - 1));
  const int sector = std::min(5, static_cast<int>(hue));
  double r = 0, g = 0, b = 0;
  switch (sector) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  const double m = v - c;
  return Eigen::Vector3f(static_cast<float>(r + m), static_cast<float>(g + m), static_cast<float>(b + m));
}

double normalise_to_range(double value, double lo, double hi) {
  if (!(hi > lo)) return 0.5;
  return (value - lo) / (hi - lo);
}

}  // namespace deform
