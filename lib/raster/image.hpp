#pragma once
// The raster image every planar stage exchanges, and reading it from disk.
#include <string>
#include <utility>
#include <vector>

namespace deform {

/// An RGBA float image with PREMULTIPLIED (associated) alpha.
///
/// Pixel (x, y) is the unit square [x, x+1] x [y, y+1] of the continuous pixel plane, y pointing down,
/// its centre at (x + 0.5, y + 0.5); every raster function of deform uses this convention.
struct Image {
  int width = 0, height = 0;
  std::vector<float> rgba;  ///< width*height*4 floats, row-major, top row first, premultiplied alpha

  Image() = default;
  /// A transparent black (0,0,0,0) image of the given size. Large buffers are backed by transparent huge
  /// pages where Linux offers them: a 2048^2 frame is 64 MB, whose 16k faults in 4 KB pages cost
  /// more than rasterizing it (docs/PERFORMANCE_HISTORY.md, "Raster buffers").
  Image(int w, int h);
  /// An image from its pixels (w*h*4 premultiplied floats); keeps `Image{w, h, pixels}` working.
  Image(int w, int h, std::vector<float> pixels) : width(w), height(h), rgba(std::move(pixels)) {}
  float* pixel(int x, int y) { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
  const float* pixel(int x, int y) const { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
};

/// Read an image through OpenImageIO (PNG, JPEG, TIFF, EXR, whatever OIIO reads).
///
/// Values are taken as stored, normalised to [0,1] for integer formats; no transfer-function
/// (sRGB -> linear) conversion is applied, so a warp of a PNG filters its encoded values.
/// Channels: 1 = grey (copied to RGB, alpha 1), 2 = grey + alpha, 3 = RGB (alpha 1), 4 or more =
/// RGB + the alpha channel OIIO names (further channels are ignored). Unassociated alpha (PNG, some
/// TIFF) is premultiplied here, explicitly (OIIO's own PNG premultiply is gamma-aware; ours is a plain
/// product so that the result is predictable). A data window smaller than the display window (EXR) is
/// placed into a transparent image of the display window's size.
///
/// @param path  image file
/// @return      the image, width x height = display window
/// @throws InputError naming the file if it cannot be opened or decoded, has no pixels, is a deep image,
///         or holds a NaN or infinite value
Image read_image(const std::string& path);

}  // namespace deform
