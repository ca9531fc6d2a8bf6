#pragma once
// Deterministic OpenEXR output of warped frames (docs/DESIGN.md section 5).
#include <string>

#include "raster/image.hpp"

namespace deform {

/// How write_exr lays out the file.
struct ExrOptions {
  bool half = true;                 ///< 16-bit half channels (false: 32-bit float)
  std::string compression = "zip";  ///< any OpenEXR compression OIIO names: none, rle, zips, zip, piz, ...
  int display_width = 0, display_height = 0;  ///< display window (output frame); 0 = image size
  int data_x = 0, data_y = 0;                 ///< origin of the image's pixels inside the display window
  /// Shrink the data window to the bounding box of pixels with non-zero alpha (the display window is
  /// unchanged): a small shape on a large frame then stores only its pixels.
  bool crop_transparent = false;
};

/// Bounding box of the pixels whose alpha is not zero, as x, y, width, height; {0,0,0,0} if none.
struct PixelBox {
  int x = 0, y = 0, width = 0, height = 0;
};
PixelBox covered_box(const Image& img);

/// Write `img` as a scanline RGBA OpenEXR file (premultiplied alpha, as stored in Image).
///
/// Data window = [data_x, data_x + width) x [data_y, data_y + height) (cropped to the covered box with
/// crop_transparent), display window = [0, display_width) x [0, display_height). The file is
/// byte-identical for identical input: DateTime is fixed to "1970:01:01 00:00:00" and no Software or
/// host attribute is written. Written atomically (write_file_atomic) with the "openexr" writer forced,
/// since the temporary name does not end in .exr.
///
/// @param path  target file
/// @param img   width x height premultiplied RGBA
/// @param opt   layout options
/// @throws RuntimeFailure if the file cannot be written or the image is empty
void write_exr(const std::string& path, const Image& img, const ExrOptions& opt = {});

}  // namespace deform
