#pragma once
// Pictures of a complex coordinate function over the image plane (`deform export coords`; the colour-coded
// coordinate plots of thesis Figures 3.5-3.13).
#include <complex>
#include <string>
#include <vector>

namespace deform {

/// Domain-colouring of one value: hue = arg(z) (0 = red, 2pi/3 = green, -2pi/3 = blue, continuous across
/// the branch cut), brightness = min(1, |z| / scale) with full saturation, so zeros are black and the
/// phase stays readable where |z| is large. out = linear RGB in [0,1].
void complex_colour(std::complex<double> z, double scale, float out[3]);

/// Write a width x height complex field as a float OpenEXR file with channels re, im, abs (the values),
/// R, G, B (complex_colour, premultiplied by A) and A = mask.
///
/// The brightness scale is the 99th percentile of |z| over the masked pixels (the maximum would be set by
/// the near-singular values next to cage vertices and leave the rest black). Outside the mask every
/// channel is 0. Deterministic and atomic like write_exr.
///
/// @param path    target .exr file
/// @param width   field width
/// @param height  field height
/// @param values  width*height values, row-major, top row first
/// @param mask    width*height flags, non-zero = inside the shape
/// @throws RuntimeFailure if the sizes disagree, a masked value is not finite, or the write fails
void write_complex_field_exr(const std::string& path, int width, int height,
                             const std::vector<std::complex<double>>& values,
                             const std::vector<unsigned char>& mask);

}  // namespace deform
