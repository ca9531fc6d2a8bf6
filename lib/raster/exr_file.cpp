#include "raster/exr_file.hpp"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

namespace deform {

void write_exr_channels(const std::string& path, const ExrLayout& layout, const float* first, long xstride,
                        long ystride) {
  if (layout.width <= 0 || layout.height <= 0 || layout.channels.empty())
    throw RuntimeFailure("cannot write " + path + ": empty image");
  OIIO::ImageSpec spec(layout.width, layout.height, static_cast<int>(layout.channels.size()),
                       layout.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  spec.x = layout.x;
  spec.y = layout.y;
  spec.full_x = 0;
  spec.full_y = 0;
  spec.full_width = layout.display_width;
  spec.full_height = layout.display_height;
  spec.channelnames = layout.channels;
  spec.alpha_channel = layout.alpha_channel;
  spec.attribute("compression", layout.compression);
  // Reproducible bytes (docs/DESIGN.md section 5): a fixed DateTime, nothing naming the host or the version.
  spec.attribute("DateTime", "1970:01:01 00:00:00");
  spec.erase_attribute("Software");
  spec.erase_attribute("HostComputer");
  spec.erase_attribute("Artist");

  // OpenEXR compresses line blocks on its own global pool: size it like parallel_for, so that
  // `--threads N` bounds the cores a farm task uses (the bytes do not depend on it).
  OIIO::attribute("exr_threads", thread_count());
  write_file_atomic(path, [&](const std::string& tmp) {
    // The temporary name ends in .tmp-PID-N: name the format, OIIO would otherwise guess it from there.
    auto out = OIIO::ImageOutput::create("openexr");
    if (!out) throw RuntimeFailure("cannot write " + path + ": no OpenEXR writer: " + OIIO::geterror());
    if (!out->open(tmp, spec)) throw RuntimeFailure("cannot write " + path + ": " + out->geterror());
    // Hand OIIO 256 rows at a time: sixteen 16-row ZIP blocks for OpenEXR's pool to compress in
    // parallel, and buffers (4 MB) small enough for malloc to reuse, instead of a fresh page-faulted
    // 32 MB buffer per frame (docs/PERFORMANCE_HISTORY.md, "Raster buffers"). Half rows are
    // converted here by parallel_for; OIIO would convert on the calling thread alone, while OpenEXR's
    // workers wait.
    constexpr int kRows = 256;
    const int nc = static_cast<int>(layout.channels.size());
    const long row_values = static_cast<long>(layout.width) * nc;
    std::vector<Imath::half> halves(layout.half ? static_cast<size_t>(kRows) * row_values : 0);
    bool ok = true;
    for (int r = 0; r < layout.height && ok; r += kRows) {
      const int e = std::min(layout.height, r + kRows);
      const char* rows = reinterpret_cast<const char*>(first) + static_cast<long>(r) * ystride;
      if (!layout.half) {
        ok = out->write_scanlines(layout.y + r, layout.y + e, 0, OIIO::TypeDesc::FLOAT, rows, xstride,
                                  ystride);
        continue;
      }
      parallel_for(e - r, 16, [&](long b, long en) {
        for (long j = b; j < en; ++j)
          for (int i = 0; i < layout.width; ++i) {
            const float* p = reinterpret_cast<const float*>(rows + j * ystride + i * xstride);
            Imath::half* h = halves.data() + j * row_values + static_cast<long>(i) * nc;
            for (int c = 0; c < nc; ++c) h[c] = Imath::half(p[c]);
          }
      });
      ok = out->write_scanlines(layout.y + r, layout.y + e, 0, OIIO::TypeDesc::HALF, halves.data());
    }
    const std::string why = ok ? std::string() : out->geterror();
    const bool closed = out->close();
    if (!ok || !closed)
      throw RuntimeFailure("cannot write " + path + ": " + (why.empty() ? out->geterror() : why));
  });
}

}  // namespace deform
