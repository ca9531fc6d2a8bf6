#include "raster/exr_write.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "raster/exr_file.hpp"

namespace deform {

PixelBox covered_box(const Image& img) {
  int x0 = img.width, y0 = img.height, x1 = -1, y1 = -1;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.pixel(x, y)[3] != 0.0f) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  if (x1 < 0) return {};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

void write_exr(const std::string& path, const Image& img, const ExrOptions& opt) {
  if (img.width <= 0 || img.height <= 0) throw RuntimeFailure("cannot write " + path + ": empty image");
  PixelBox box{0, 0, img.width, img.height};
  if (opt.crop_transparent) {
    box = covered_box(img);
    // OpenEXR needs a non-empty data window: a fully transparent frame keeps one transparent pixel.
    if (box.width == 0) box = {0, 0, 1, 1};
  }
  ExrLayout layout;
  layout.width = box.width;
  layout.height = box.height;
  layout.x = opt.data_x + box.x;
  layout.y = opt.data_y + box.y;
  layout.display_width = opt.display_width > 0 ? opt.display_width : img.width;
  layout.display_height = opt.display_height > 0 ? opt.display_height : img.height;
  layout.half = opt.half;
  layout.compression = opt.compression;
  layout.channels = {"R", "G", "B", "A"};
  layout.alpha_channel = 3;
  const float* first = img.pixel(box.x, box.y);
  write_exr_channels(path, layout, first, 4 * sizeof(float),
                     static_cast<long>(img.width) * 4 * sizeof(float));
}

}  // namespace deform
