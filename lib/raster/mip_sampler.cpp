#include "raster/mip_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"

namespace deform {

MipPyramid build_mip_pyramid(const Image& img) {
  MipPyramid mip;
  mip.levels.emplace_back(img.width, img.height);  // through Image(w, h): huge pages for big sources
  std::copy(img.rgba.begin(), img.rgba.end(), mip.levels[0].rgba.begin());
  while (mip.levels.back().width > 1 || mip.levels.back().height > 1) {
    const Image& a = mip.levels.back();
    Image b((a.width + 1) / 2, (a.height + 1) / 2);
    parallel_for(b.height, 16, [&](long y0, long y1) {
      for (long y = y0; y < y1; ++y) {
        const int ya = static_cast<int>(2 * y), yb = std::min(ya + 1, a.height - 1);
        for (int x = 0; x < b.width; ++x) {
          const int xa = 2 * x, xb = std::min(xa + 1, a.width - 1);
          const float *p = a.pixel(xa, ya), *q = a.pixel(xb, ya), *r = a.pixel(xa, yb), *s = a.pixel(xb, yb);
          float* d = b.pixel(x, static_cast<int>(y));
          for (int c = 0; c < 4; ++c) d[c] = 0.25f * ((p[c] + q[c]) + (r[c] + s[c]));
        }
      }
    });
    mip.levels.push_back(std::move(b));
  }
  return mip;
}

Footprint make_footprint(const double J[4], int levels, Filter filter, int max_anisotropy) {
  Footprint fp;
  if (filter == Filter::kBilinear || levels <= 1) return fp;
  // Eigen-decomposition of J J^T (2x2 symmetric): its eigenvalues are s1^2 >= s2^2, and the first
  // eigenvector is the major axis of the footprint ellipse in source space.
  const double a = J[0] * J[0] + J[1] * J[1], b = J[0] * J[2] + J[1] * J[3], c = J[2] * J[2] + J[3] * J[3];
  const double mean = 0.5 * (a + c), diff = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  const double s1 = std::sqrt(std::max(0.0, mean + diff)), s2 = std::sqrt(std::max(0.0, mean - diff));
  if (!(s1 > 1.0)) return fp;  // magnification or identity: bilinear on level 0
  double ax = 1, ay = 0;       // major-axis direction
  if (diff > 0) {
    ax = b, ay = (mean + diff) - a;
    if (std::abs(ax) + std::abs(ay) < 1e-12 * (a + c)) ax = (mean + diff) - c, ay = b;
    const double len = std::hypot(ax, ay);
    ax /= len, ay /= len;
  }
  int n = 1;
  if (filter == Filter::kAnisotropic && max_anisotropy > 1) {
    const double ratio = s2 > 0 ? s1 / s2 : max_anisotropy;
    // Up to 25% anisotropy is filtered isotropically (one probe, slightly blurred across the minor
    // axis): conformal maps, the planar methods' output, have ratio 1 up to discretization, and a
    // second probe there would double the lookups for nothing visible.
    n = static_cast<int>(std::min<double>(max_anisotropy, std::ceil(ratio - 0.25)));
    n = std::max(1, n);
  }
  const double lod = std::clamp(std::log2(s1 / n), 0.0, static_cast<double>(levels - 1));
  fp.level = std::min(static_cast<int>(lod), levels - 1);
  fp.blend = static_cast<float>(lod - fp.level);
  if (fp.level == levels - 1) fp.blend = 0;
  fp.probes = n;
  // n probes spread evenly over the major axis (length 2 * s1 / 2 = s1 per output pixel).
  fp.step_x = static_cast<float>(ax * s1 / n);
  fp.step_y = static_cast<float>(ay * s1 / n);
  return fp;
}

}  // namespace deform
