#pragma once
// The one EXR writer: OpenImageIO's OpenEXR writer through the image I/O plugin (image_io_plugin.hpp),
// fixed metadata, forced format, atomic rename.
#include <string>
#include <vector>

namespace deform {

/// Layout of a scanline OpenEXR file with float input channels.
struct ExrLayout {
  int width = 0, height = 0;                  ///< data window size
  int x = 0, y = 0;                           ///< data window origin in the display window
  int display_width = 0, display_height = 0;  ///< display window [0,w) x [0,h)
  bool half = true;                           ///< store as half (else float)
  std::string compression = "zip";
  std::vector<std::string> channels;  ///< channel names, in the order of the input floats
  int alpha_channel = -1;             ///< index of the alpha channel in `channels`, -1 none
};

/// Write height rows of width pixels of `channels.size()` floats each, pixel (i, j) starting at
/// `first + j * ystride + i * xstride` (strides in bytes), to `path` atomically and reproducibly.
///
/// @throws RuntimeFailure if OpenImageIO refuses or the write fails
void write_exr_channels(const std::string& path, const ExrLayout& layout, const float* first, long xstride,
                        long ystride);

}  // namespace deform
