#include <catch2/catch.hpp>

#include "core/colour_map.hpp"

using namespace deform;

TEST_CASE("palette colours hit their stops, interpolate between them and clamp outside [0, 1]") {
  // The ends of viridis are its published dark purple and yellow.
  CHECK(palette_colour(0.0, Palette::kViridis) == Rgb8{68, 1, 84});
  CHECK(palette_colour(1.0, Palette::kViridis) == Rgb8{253, 231, 37});
  CHECK(palette_colour(-3.0, Palette::kViridis) == palette_colour(0.0, Palette::kViridis));
  CHECK(palette_colour(7.0, Palette::kViridis) == palette_colour(1.0, Palette::kViridis));
  // The diverging palette is white-ish at its centre and symmetric in lightness.
  const Rgb8 mid = palette_colour(0.5, Palette::kDiverging);
  CHECK(mid[0] == mid[1]);
  CHECK(mid[1] == mid[2]);
  CHECK(mid[0] > 230);
  // Midway between two stops is the mean of the stops (to 8-bit rounding).
  const Eigen::Vector3f a = palette_colour_float(0.25, Palette::kViridis);
  const Eigen::Vector3f b = palette_colour_float(0.375, Palette::kViridis);
  const Eigen::Vector3f m = palette_colour_float(0.3125, Palette::kViridis);
  CHECK((m - 0.5f * (a + b)).cwiseAbs().maxCoeff() <= 1.0f / 255.0f);
  // Viridis grows in lightness (a rough luma) from end to end: magnitudes read as brighter.
  float previous = -1;
  for (int i = 0; i <= 16; ++i) {
    const Eigen::Vector3f c = palette_colour_float(i / 16.0, Palette::kViridis);
    const float luma = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
    CHECK(luma > previous);
    previous = luma;
  }
  CHECK(palette_colour(std::nan(""), Palette::kViridis) == Rgb8{128, 128, 128});
}

TEST_CASE("index colours are distinct for neighbouring indices and in range") {
  for (int i = 0; i < 64; ++i) {
    const Eigen::Vector3f c = index_colour(i), d = index_colour(i + 1);
    CHECK(c.minCoeff() >= 0.0f);
    CHECK(c.maxCoeff() <= 1.0f);
    CHECK((c - d).norm() > 0.2f);
  }
  Palette p;
  CHECK(parse_palette("diverging", p));
  CHECK(p == Palette::kDiverging);
  CHECK_FALSE(parse_palette("jet", p));
  CHECK(normalise_to_range(3, 2, 4) == 0.5);
  CHECK(normalise_to_range(3, 4, 4) == 0.5);
}
