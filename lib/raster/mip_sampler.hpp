#pragma once
// Filtered lookups in an image: a box-filtered mip pyramid, sampled bilinearly, trilinearly, or
// anisotropically along the major axis of a pixel's source footprint (the way GPUs filter textures).
#include <algorithm>
#include <cmath>
#include <vector>

#include "raster/image.hpp"

namespace deform {

/// Levels of a mip pyramid: level 0 is the image, level l+1 the 2x2 box average of level l, of size
/// ceil(w/2) x ceil(h/2) (an odd last row/column is averaged with its clamped copy), down to 1 x 1.
/// Level-l continuous coordinates are level-0 coordinates divided by 2^l.
struct MipPyramid {
  std::vector<Image> levels;
};

/// Build the pyramid of `img` (premultiplied RGBA, so averaging is correct at silhouettes).
MipPyramid build_mip_pyramid(const Image& img);

/// How a source footprint is filtered.
enum class Filter {
  kBilinear,    ///< level 0 only, bilinear: right at magnification, aliases when shrinking
  kTrilinear,   ///< isotropic: level from the footprint's major axis (blurs anisotropic shrinking)
  kAnisotropic  ///< level from major axis / probes, up to max_anisotropy trilinear probes along it
};

/// Per-triangle filter set-up derived from the affine map's Jacobian (constant on a triangle).
struct Footprint {
  float step_x = 0, step_y = 0;  ///< offset between probes, level-0 source pixels
  int probes = 1;                ///< trilinear lookups along the major axis
  int level = 0;                 ///< finer mip level
  float blend = 0;               ///< weight of level + 1 (0: bilinear on `level` only)
};

/// Filter set-up for the footprint J * (unit output pixel), J = d source / d output (2 x 2, row-major
/// {dxs/dx, dxs/dy, dys/dx, dys/dy}), in a pyramid of `levels` levels.
///
/// Singular values s1 >= s2 of J give the ellipse axes; n = min(max_anisotropy, ceil(s1 / s2)) probes
/// are spaced along the major axis and each filters at level log2(s1 / n), clamped to [0, levels-1];
/// ratios below 1.25 use one probe.
Footprint make_footprint(const double J[4], int levels, Filter filter, int max_anisotropy);

/// Bilinear lookup at continuous coordinates (x, y) of one level (pixel centres at +0.5), clamped to the
/// edge. At a pixel centre it returns that pixel exactly.
inline void sample_bilinear(const Image& level, double x, double y, float out[4]);

/// Filtered lookup at level-0 coordinates (x, y) with a footprint from make_footprint.
inline void sample_footprint(const MipPyramid& mip, const Footprint& fp, double x, double y, float out[4]);

#if defined(__GNUC__)
#define DEFORM_HOT_INLINE inline __attribute__((always_inline))
#else
#define DEFORM_HOT_INLINE inline
#endif

// ---- inline definitions: these run once per output pixel and per probe, so they must inline into the
// rasterizer's resolve loop (docs/PERFORMANCE_HISTORY.md, "Raster buffers").

DEFORM_HOT_INLINE void sample_bilinear(const Image& level, double x, double y, float out[4]) {
  const double fxs = x - 0.5, fys = y - 0.5;
  const double x0f = std::floor(fxs), y0f = std::floor(fys);
  const float fx = static_cast<float>(fxs - x0f), fy = static_cast<float>(fys - y0f);
  const int w = level.width, h = level.height;
  const float *p, *q, *r, *s;
  if (x0f >= 0 && y0f >= 0 && x0f < w - 1 && y0f < h - 1) {  // interior: the four texels are adjacent
    p = level.pixel(static_cast<int>(x0f), static_cast<int>(y0f));
    q = p + 4, r = p + 4 * static_cast<long>(w), s = r + 4;
  } else {
    // Clamp in double before converting: far-away coordinates must not overflow int.
    const int x0 = static_cast<int>(std::clamp(x0f, 0.0, w - 1.0)),
              x1 = static_cast<int>(std::clamp(x0f + 1, 0.0, w - 1.0)),
              y0 = static_cast<int>(std::clamp(y0f, 0.0, h - 1.0)),
              y1 = static_cast<int>(std::clamp(y0f + 1, 0.0, h - 1.0));
    p = level.pixel(x0, y0), q = level.pixel(x1, y0), r = level.pixel(x0, y1), s = level.pixel(x1, y1);
  }
  for (int c = 0; c < 4; ++c) {
    const float top = p[c] + fx * (q[c] - p[c]), bottom = r[c] + fx * (s[c] - r[c]);
    out[c] = top + fy * (bottom - top);
  }
}

DEFORM_HOT_INLINE void sample_trilinear(const MipPyramid& mip, const Footprint& fp, double x, double y,
                                        float out[4]) {
  const double k = 1.0 / static_cast<double>(1 << fp.level);
  sample_bilinear(mip.levels[fp.level], x * k, y * k, out);
  if (fp.blend > 0) {
    float o2[4];
    sample_bilinear(mip.levels[fp.level + 1], x * k * 0.5, y * k * 0.5, o2);
    for (int c = 0; c < 4; ++c) out[c] += fp.blend * (o2[c] - out[c]);
  }
}

DEFORM_HOT_INLINE void sample_footprint(const MipPyramid& mip, const Footprint& fp, double x, double y,
                                        float out[4]) {
  if (fp.probes <= 1) {
    sample_trilinear(mip, fp, x, y, out);
    return;
  }
  float acc[4] = {0, 0, 0, 0}, o[4];
  const double first = -0.5 * (fp.probes - 1);
  for (int i = 0; i < fp.probes; ++i) {
    const double t = first + i;
    sample_trilinear(mip, fp, x + t * fp.step_x, y + t * fp.step_y, o);
    for (int c = 0; c < 4; ++c) acc[c] += o[c];
  }
  const float inv = 1.0f / fp.probes;
  for (int c = 0; c < 4; ++c) out[c] = acc[c] * inv;
}

}  // namespace deform
