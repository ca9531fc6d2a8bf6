#include "diff/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "raster/image_io.hpp"

namespace deform {

ImageDiff diff_pixels(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
                      int channels, double warn, double fail, int x0, int y0) {
  ImageDiff d;
  d.width_a = d.width_b = width;
  d.height_a = d.height_b = height;
  d.channels_a = d.channels_b = channels;
  d.size_equal = d.channels_equal = true;
  d.pixels = static_cast<long>(width) * height;
  // Serial sums in pixel order: the figures do not depend on any thread count.
  double sum = 0, sum2 = 0;
  long n = 0;
  double peak = 1.0;  // as OIIO's compare: the larger of 1 and the brightest value of either image
  for (long p = 0; p < d.pixels; ++p) {
    bool warned = false, failed = false;
    for (int c = 0; c < channels; ++c) {
      const size_t i = static_cast<size_t>(p) * channels + c;
      const double va = a[i], vb = b[i];
      double e;
      if (!std::isfinite(va) || !std::isfinite(vb)) {
        // identical non-finite values (both +inf, both NaN) are equal, as in idiff
        const bool same = (std::isnan(va) && std::isnan(vb)) || va == vb;
        if (same) continue;
        ++d.nan_count;
        e = INFINITY;
      } else {
        e = std::abs(vb - va);
        peak = std::max(peak, std::max(va, vb));
        sum += e;
        sum2 += e * e;
        ++n;
        if (e > d.max) {
          d.max = e;
          d.max_x = x0 + static_cast<int>(p % width);
          d.max_y = y0 + static_cast<int>(p / width);
          d.max_channel = c;
        }
      }
      if (e > warn) warned = true;
      if (e > fail) failed = true;
    }
    d.warn_count += warned;
    d.fail_count += failed;
  }
  const long values = d.pixels * channels;
  d.mean = values ? sum / values : 0.0;
  d.rms = values ? std::sqrt(sum2 / values) : 0.0;
  d.psnr = d.rms > 0 ? 20.0 * std::log10(peak / d.rms) : std::numeric_limits<double>::infinity();
  (void)n;
  return d;
}

namespace {

struct Pixels {
  int width = 0, height = 0, channels = 0, x0 = 0, y0 = 0;      // data window
  int full_width = 0, full_height = 0, full_x = 0, full_y = 0;  // display window
  std::vector<std::string> channel_names;
  int alpha_channel = -1;
  std::vector<float> data;
};

Pixels read_pixels(const std::string& path) {
  StoredImage s;
  std::string why;
  const ImageIoStatus st = image_io_plugin().read_buffer(path, s, why);
  if (st == ImageIoStatus::kOpenFailed) {
    if (why.empty()) why = "cannot be read";
    throw InputError(path, "cannot read image: " + why);
  }
  if (st == ImageIoStatus::kReadFailed) throw InputError(path, "cannot read pixels: " + why);
  Pixels p;
  p.width = s.width;
  p.height = s.height;
  p.channels = s.channels;
  p.x0 = s.x;
  p.y0 = s.y;
  p.full_width = s.full_width;
  p.full_height = s.full_height;
  p.full_x = s.full_x;
  p.full_y = s.full_y;
  p.channel_names = std::move(s.channel_names);
  p.alpha_channel = s.alpha_channel;
  p.data = std::move(s.data);
  return p;
}

/// The pixels of `p` placed in the window (x0, y0, w, h), zero outside p's data window: an EXR
/// data window holds the pixels written, everything else in the frame is transparent black.
std::vector<float> place(const Pixels& p, int x0, int y0, int w, int h) {
  std::vector<float> out(static_cast<size_t>(w) * h * p.channels, 0.0f);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      for (int c = 0; c < p.channels; ++c)
        out[((static_cast<size_t>(y + p.y0 - y0) * w) + (x + p.x0 - x0)) * p.channels + c] =
            p.data[((static_cast<size_t>(y) * p.width) + x) * p.channels + c];
  return out;
}

bool same_frame(const Pixels& a, const Pixels& b) {
  return a.full_width == b.full_width && a.full_height == b.full_height && a.full_x == b.full_x &&
         a.full_y == b.full_y;
}

bool same_data_window(const Pixels& a, const Pixels& b) {
  return a.x0 == b.x0 && a.y0 == b.y0 && a.width == b.width && a.height == b.height;
}

}  // namespace

DifferenceImage difference_image(const std::string& path_a, const std::string& path_b, double scale) {
  const Pixels a = read_pixels(path_a);
  const Pixels b = read_pixels(path_b);
  if (!same_frame(a, b) || a.channels != b.channels)
    throw InputError(path_b, "no difference image: its size " + std::to_string(b.full_width) + "x" +
                                 std::to_string(b.full_height) + "x" + std::to_string(b.channels) + " is not that of " +
                                 path_a + " (" + std::to_string(a.full_width) + "x" + std::to_string(a.full_height) +
                                 "x" + std::to_string(a.channels) + ")");
  DifferenceImage d;
  d.full_width = a.full_width;
  d.full_height = a.full_height;
  d.channel_names = a.channel_names;
  d.channel_names.resize(static_cast<size_t>(a.channels));
  for (size_t c = 0; c < d.channel_names.size(); ++c)
    if (d.channel_names[c].empty()) d.channel_names[c] = "channel" + std::to_string(c);
  d.alpha_channel = a.alpha_channel;
  std::vector<float> va, vb;
  if (same_data_window(a, b)) {
    d.x = a.x0, d.y = a.y0, d.width = a.width, d.height = a.height;
  } else {
    d.x = std::min(a.x0, b.x0), d.y = std::min(a.y0, b.y0);
    d.width = std::max(a.x0 + a.width, b.x0 + b.width) - d.x;
    d.height = std::max(a.y0 + a.height, b.y0 + b.height) - d.y;
    va = place(a, d.x, d.y, d.width, d.height);
    vb = place(b, d.x, d.y, d.width, d.height);
  }
  const std::vector<float>& pa = va.empty() ? a.data : va;
  const std::vector<float>& pb = vb.empty() ? b.data : vb;
  d.data.resize(pa.size());
  // float arithmetic as OIIO's absdiff and mul: |a - b| in float, then times the scale in float
  const float k = static_cast<float>(scale);
  for (size_t i = 0; i < pa.size(); ++i) {
    const float e = std::abs(pa[i] - pb[i]);
    d.data[i] = k == 1.0f ? e : e * k;
  }
  return d;
}

ImageDiff diff_images(const std::string& path_a, const std::string& path_b, double warn, double fail) {
  const Pixels a = read_pixels(path_a);
  const Pixels b = read_pixels(path_b);
  ImageDiff d;
  const bool frame_equal = same_frame(a, b);
  if (frame_equal && a.channels == b.channels) {
    if (same_data_window(a, b)) {
      d = diff_pixels(a.data, b.data, a.width, a.height, a.channels, warn, fail, a.x0, a.y0);
    } else {
      // different data windows in one frame: compare over their union
      const int x0 = std::min(a.x0, b.x0), y0 = std::min(a.y0, b.y0);
      const int w = std::max(a.x0 + a.width, b.x0 + b.width) - x0;
      const int h = std::max(a.y0 + a.height, b.y0 + b.height) - y0;
      d = diff_pixels(place(a, x0, y0, w, h), place(b, x0, y0, w, h), w, h, a.channels, warn, fail, x0, y0);
    }
  }
  d.width_a = a.full_width;
  d.height_a = a.full_height;
  d.channels_a = a.channels;
  d.width_b = b.full_width;
  d.height_b = b.full_height;
  d.channels_b = b.channels;
  d.size_equal = frame_equal;
  d.channels_equal = a.channels == b.channels;
  return d;
}

}  // namespace deform
