#pragma once
// 8-bit RGBA pictures (previews, contact sheets, diff images) and how they reach disk: PNG through the
// image I/O plugin (image_io_plugin.hpp), and text labels drawn with OpenImageIO's render_text.
#include <cstdint>
#include <string>
#include <vector>

namespace deform {

/// An 8-bit RGBA picture with UNASSOCIATED alpha (as PNG stores it). Pixel (x, y) as in raster/image.hpp:
/// row-major, top row first.
struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes

  Rgba8Image() = default;
  /// A picture of the given size filled with one colour (r, g, b, a bytes).
  Rgba8Image(int w, int h, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0, std::uint8_t a = 0);
  std::uint8_t* pixel(int x, int y) { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
  const std::uint8_t* pixel(int x, int y) const { return rgba.data() + (static_cast<size_t>(y) * width + x) * 4; }
};

/// Write `image` as a PNG, atomically (core/atomic_file.hpp): 8-bit RGB when every pixel is opaque,
/// else RGBA. The bytes depend on the pixels only: zlib level 1, no row filter, no time or software chunk.
///
/// @param path   the .png file
/// @param image  at least 1 x 1
/// @throws InputError naming `path` if it is a folder or another non-regular file; RuntimeFailure if it
///         cannot be written (the plugin's message) or the plugin cannot be loaded
void write_png(const std::string& path, const Rgba8Image& image);

/// The TrueType file labels are drawn with: $DEFORM_FONT if set, else DejaVu Sans from Debian's
/// fonts-dejavu-core (/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf). A path, never a font name, so
/// that the machine's font configuration cannot change a picture.
/// @throws RuntimeFailure (exit 1: an installation problem) if the file does not exist
std::string label_font_file();

/// Draw `text` into `image` (in place) with the label font, opaque `colour` blended by the glyphs'
/// coverage.
///
/// @param x, y       the left end of the baseline, pixels (text outside the picture is clipped)
/// @param font_size  pixel height of the font, > 0
/// @param colour     r, g, b bytes
/// @throws RuntimeFailure if the font is missing or OpenImageIO cannot draw
void draw_text(Rgba8Image& image, int x, int y, const std::string& text, int font_size, const std::uint8_t colour[3]);

}  // namespace deform
