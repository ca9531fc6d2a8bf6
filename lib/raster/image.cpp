#include "raster/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#include "raster/image_io.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace deform {

Image::Image(int w, int h) : width(w), height(h) {
  const size_t n = static_cast<size_t>(std::max(0, w)) * std::max(0, h) * 4;
  rgba.reserve(n);  // allocated, not yet touched
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr size_t kHuge = size_t(2) << 20;
  if (n * sizeof(float) >= 2 * kHuge) {
    const auto begin = reinterpret_cast<uintptr_t>(rgba.data());
    const uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t last = (begin + n * sizeof(float)) & ~(kHuge - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);  // a hint only
  }
#endif
  rgba.resize(n, 0.0f);
}

Image read_image(const std::string& path) {
  // The stored (unassociated) values, so that the premultiply below is the only one applied.
  StoredImage spec;
  std::string why;
  const ImageIoStatus st = image_io_plugin().read_stored(path, spec, why);
  if (st == ImageIoStatus::kOpenFailed)
    throw InputError(path, "cannot read image" + (why.empty() ? std::string() : ": " + why));
  if (spec.deep) throw InputError(path, "deep images are not supported");
  if (spec.width <= 0 || spec.height <= 0 || spec.channels <= 0 || spec.full_width <= 0 ||
      spec.full_height <= 0)
    throw InputError(path, "image has no pixels");
  if (st == ImageIoStatus::kReadFailed)
    throw InputError(path, "cannot decode image" + (why.empty() ? std::string() : ": " + why));
  const int nc = spec.channels, w = spec.width, h = spec.height;
  const std::vector<float>& data = spec.data;
  for (float v : data)
    if (!std::isfinite(v)) throw InputError(path, "image holds NaN or infinite values");

  int alpha = spec.alpha_channel;
  if (alpha < 0 && nc == 2) alpha = 1;                 // grey + alpha without a channel name
  if (alpha >= 0 && nc >= 3 && alpha < 3) alpha = -1;  // an alpha among the first three: treat as colour
  const bool grey = nc < 3;
  const bool unassociated = spec.unassociated;

  // The image covers the display window; the data window is placed inside it (EXR allows both to differ).
  Image img(spec.full_width, spec.full_height);
  for (int y = 0; y < h; ++y) {
    const int oy = spec.y - spec.full_y + y;
    if (oy < 0 || oy >= img.height) continue;
    for (int x = 0; x < w; ++x) {
      const int ox = spec.x - spec.full_x + x;
      if (ox < 0 || ox >= img.width) continue;
      const float* s = data.data() + (static_cast<size_t>(y) * w + x) * nc;
      float* d = img.pixel(ox, oy);
      const float a = alpha >= 0 ? s[alpha] : 1.0f;
      const float k = unassociated ? a : 1.0f;
      for (int c = 0; c < 3; ++c) d[c] = (grey ? s[0] : s[c]) * k;
      d[3] = a;
    }
  }
  return img;
}

}  // namespace deform
