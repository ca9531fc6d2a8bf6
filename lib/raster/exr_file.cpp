#include "raster/exr_file.hpp"

#include <Imath/half.h>

#include <algorithm>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "raster/image_io.hpp"

namespace deform {

void write_exr_channels(const std::string& path, const ExrLayout& layout, const float* first, long xstride,
                        long ystride) {
  if (layout.width <= 0 || layout.height <= 0 || layout.channels.empty())
    throw RuntimeFailure("cannot write " + path + ": empty image");
  const ImageIoPlugin& io = image_io_plugin();
  write_file_atomic(path, [&](const std::string& tmp) {
    // The plugin writes (OpenImageIO's OpenEXR writer, fixed metadata: image_io_plugin.hpp) 256 rows
    // at a time: sixteen 16-row ZIP blocks for OpenEXR's pool to compress in parallel, and buffers
    // (4 MB) small enough for malloc to reuse, instead of a fresh page-faulted 32 MB buffer per frame
    // (docs/PERFORMANCE_HISTORY.md, "Raster buffers"). Half rows are converted here by
    // parallel_for; OIIO would convert on the calling thread alone, while OpenEXR's workers wait.
    // OpenEXR's global pool is sized like parallel_for, so that `--threads N` bounds the cores a farm
    // task uses (the bytes do not depend on it).
    constexpr int kRows = 256;
    const int nc = static_cast<int>(layout.channels.size());
    const long row_values = static_cast<long>(layout.width) * nc;
    std::vector<Imath::half> halves(layout.half ? static_cast<size_t>(kRows) * row_values : 0);
    const std::string why = io.write_exr(tmp, layout, thread_count(), kRows, [&](int r, int e) {
      const char* rows = reinterpret_cast<const char*>(first) + static_cast<long>(r) * ystride;
      if (!layout.half) return ExrRows{rows, false, xstride, ystride};
      parallel_for(e - r, 16, [&](long b, long en) {
        for (long j = b; j < en; ++j)
          for (int i = 0; i < layout.width; ++i) {
            const float* p = reinterpret_cast<const float*>(rows + j * ystride + i * xstride);
            Imath::half* h = halves.data() + j * row_values + static_cast<long>(i) * nc;
            for (int c = 0; c < nc; ++c) h[c] = Imath::half(p[c]);
          }
      });
      return ExrRows{halves.data(), true, 0, 0};
    });
    if (!why.empty()) throw RuntimeFailure("cannot write " + path + ": " + why);
  });
}

}  // namespace deform
