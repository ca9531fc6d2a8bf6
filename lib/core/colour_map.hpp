#pragma once
// Colours for pictures of scalar fields and of per-bone fields: one palette table shared by every
// picture deform writes (previews, diff images, PLY vertex colours), so that one value has one colour
// everywhere. Colours are linear 8-bit sRGB-encoded triples as PNG and PLY store them.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

namespace deform {

enum class Palette {
  kViridis,    ///< perceptually uniform dark blue -> green -> yellow: magnitudes (distances, |f'|, weights)
  kDiverging,  ///< blue -> white -> red, white at 0.5: signed values (re, im, log |f'|) mapped to [0, 1]
};

using Rgb8 = std::array<std::uint8_t, 3>;

/// The palette named `name` (viridis | diverging); false for another name.
bool parse_palette(const std::string& name, Palette& out);

/// Colour of t in [0, 1] (clamped; NaN gives mid grey 128, 128, 128, which no palette entry is).
///
/// @param t        value already normalised to [0, 1]
/// @param palette  which table
/// @return         8-bit RGB, piecewise linear between the palette's 9 stops
Rgb8 palette_colour(double t, Palette palette);

/// The same colour as three floats in [0, 1] (exactly palette_colour / 255).
Eigen::Vector3f palette_colour_float(double t, Palette palette);

/// Distinct colour of bone (or handle, or function) `index` >= 0, for pictures that colour every
/// field at once as a weight-blended mixture (thesis Figure 2.1): hues spaced by the golden angle so
/// that neighbouring indices differ strongly, saturation 0.75, value 0.95.
///
/// @param index  0-based index; negative indices are treated as 0
/// @return       three floats in [0, 1]
Eigen::Vector3f index_colour(int index);

/// t = (value - lo) / (hi - lo), or 0.5 when hi <= lo (a constant field); not clamped.
double normalise_to_range(double value, double lo, double hi);

}  // namespace deform
