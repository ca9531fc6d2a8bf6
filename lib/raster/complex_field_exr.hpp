#pragma once
// Pictures of a complex coordinate function over the image plane (`deform export coords`; the colour-coded
// coordinate plots of thesis Figures 3.5-3.13).
#include <complex>
#include <string>
#include <vector>

namespace deform {

/// Domain-colouring of one value: hue = arg(z) (0 = red, 2pi/3 = green, -2pi/3 = blue, continuous across
/// the branch cut), brightness = min(1, |z| / scale) with full saturation, so zeros are black and the
/// phase stays readable where |z| is large. out = display (sRGB-encoded) RGB in [0,1].
void complex_colour(std::complex<double> z, double scale, float out[3]);

/// What the R, G, B channels of write_complex_field_exr show.
enum class FieldColours {
  kDomain,  ///< complex_colour: hue = phase, brightness = modulus
  kReal,    ///< diverging blue - grey - red map of Re z in [-scale, scale] (Moreland's cool-warm ends)
  kImag,    ///< the same map of Im z
  kAbs      ///< sequential viridis-like map of |z| in [0, scale] (5 control colours, perceptually ordered)
};

/// Display colour of `z` under `colours` with the given scale (see FieldColours). out = sRGB in [0,1].
void field_colour(std::complex<double> z, double scale, FieldColours colours, float out[3]);

/// Write a width x height complex field as a float OpenEXR file with channels re, im, abs (the values),
/// R, G, B (field_colour, decoded from sRGB to linear so that an EXR viewer's display transform shows the
/// map's colours; premultiplied by A) and A = mask.
///
/// The scale is the 99th percentile over the masked pixels of |z| (kDomain, kAbs), |Re z| or |Im z|: the
/// maximum would be set by the near-singular values next to cage vertices and leave the rest flat.
/// Outside the mask every channel is 0. Deterministic and atomic like write_exr.
///
/// @param path    target .exr file
/// @param width   field width
/// @param height  field height
/// @param values  width*height values, row-major, top row first
/// @param mask    width*height flags, non-zero = inside the shape
/// @param colours what R, G, B show (thesis Fig. 3.5 colours Re, Fig. 3.7 |.|, Re, Im, Figs. 3.11, 3.13 |.|)
/// @throws RuntimeFailure if the sizes disagree, a masked value is not finite, or the write fails
void write_complex_field_exr(const std::string& path, int width, int height,
                             const std::vector<std::complex<double>>& values,
                             const std::vector<unsigned char>& mask,
                             FieldColours colours = FieldColours::kDomain);

}  // namespace deform
