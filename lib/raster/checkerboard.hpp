#pragma once
// A procedurally generated test image: a checkerboard, the texture that shows conformality at a
// glance (thesis Figure 4.10: a conformal map keeps its squares square, only scaled and turned).
#include "raster/image.hpp"

namespace deform {

/// A checkerboard of `squares` squares across the width, each side = width / squares pixels (the
/// last column and row may be cut), the top-left square dark. Dark squares are near black; light
/// squares shade from warm at the left to cool at the right and from dim at the top to bright at the
/// bottom, so that a fold, a flip or a spill of the image shows which part of the source went where.
/// Every pixel is the colour at its centre (x + 0.5, y + 0.5), opaque (alpha 1): no randomness, no
/// antialiasing, the same bytes on every machine for the same arguments.
///
/// @param width    image width in pixels, >= 1
/// @param height   image height in pixels, >= 1
/// @param squares  squares across the width, 1..width
/// @return         the width x height image (RGBA, premultiplied: alpha is 1 everywhere)
/// @throws InternalError for arguments outside those ranges (the job parser refuses them first)
Image checkerboard_image(int width, int height, int squares);

}  // namespace deform
