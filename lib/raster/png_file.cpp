// PNG writing and text labels through the image I/O plugin (png_file.hpp).
#include "raster/png_file.hpp"

#include <cstdlib>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "raster/image_io.hpp"

namespace deform {
namespace {
/// zlib level of every PNG: fast (a 2048 x 2048 preview's compression would otherwise cost more than
/// its rendering, docs/PERFORMANCE.md), fixed so that the bytes depend on the pixels only.
constexpr int kPngLevel = 1;
}  // namespace

Rgba8Image::Rgba8Image(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a)
    : width(w), height(h), rgba(static_cast<size_t>(w > 0 ? w : 0) * (h > 0 ? h : 0) * 4) {
  for (size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = r;
    rgba[i + 1] = g;
    rgba[i + 2] = b;
    rgba[i + 3] = a;
  }
}

void write_png(const std::string& path, const Rgba8Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4)
    throw InternalError("write_png", "an empty or inconsistent picture for " + path);
  check_output_target(path);
  const ImageIoPlugin& plugin = image_io_plugin();
  // An opaque picture (every preview) is written as RGB: a quarter fewer bytes to compress.
  bool opaque = true;
  for (size_t i = 3; i < image.rgba.size() && opaque; i += 4) opaque = image.rgba[i] == 255;
  std::vector<std::uint8_t> rgb;
  if (opaque) {
    rgb.resize(image.rgba.size() / 4 * 3);
    for (size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) {
      rgb[j] = image.rgba[i];
      rgb[j + 1] = image.rgba[i + 1];
      rgb[j + 2] = image.rgba[i + 2];
    }
  }
  write_file_atomic(path, [&](const std::string& tmp) {
    const std::string why = opaque ? plugin.write_png(tmp, image.width, image.height, 3, rgb.data(), kPngLevel)
                                   : plugin.write_png(tmp, image.width, image.height, 4, image.rgba.data(), kPngLevel);
    if (!why.empty()) throw RuntimeFailure("cannot write " + path + ": " + why);
  });
}

std::string label_font_file() {
  const char* env = std::getenv("DEFORM_FONT");
  const std::string file = env && *env ? env : "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw RuntimeFailure("the label font " + file + " does not exist: install fonts-dejavu-core (scripts/install_deps.sh) "
                         "or name a TrueType file in DEFORM_FONT");
  return file;
}

void draw_text(Rgba8Image& image, int x, int y, const std::string& text, int font_size, const std::uint8_t colour[3]) {
  if (text.empty() || image.width <= 0 || image.height <= 0) return;
  const std::string font = label_font_file();
  const float c[4] = {colour[0] / 255.0f, colour[1] / 255.0f, colour[2] / 255.0f, 1.0f};
  const std::string why =
      image_io_plugin().render_text(image.rgba.data(), image.width, image.height, x, y, text, font_size, font, c);
  if (!why.empty()) throw RuntimeFailure("cannot draw the label '" + text + "' with " + font + ": " + why);
}

}  // namespace deform
