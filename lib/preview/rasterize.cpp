// The band rasterizer (rasterize.hpp).
#include "preview/rasterize.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace deform {
namespace {

/// A projected face ready for edge tests: vertices in an order of positive area.
struct PlacedFace {
  double x[3], y[3], z[3];
  int corner[3];  ///< which of the face's vertices 0, 1, 2 each placed vertex is
  int x_lo, x_hi, y_lo, y_hi;  ///< pixel range, inclusive, clipped to the picture
};

/// Whether the edge p -> q (of a positively oriented triangle) owns the centres lying on it: the
/// rule is antisymmetric, so of the two faces sharing an edge (which run it in opposite directions)
/// exactly one does.
bool owns_edge(double px, double py, double qx, double qy) {
  const double dx = qx - px, dy = qy - py;
  return dy > 0 || (dy == 0 && dx < 0);
}

bool place_face(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F, long f, int width, int height, PlacedFace& out) {
  int c[3] = {0, 1, 2};
  for (int k = 0; k < 3; ++k) {
    const int v = F(f, k);
    if (v < 0 || v >= P.rows()) throw InternalError("rasterize_bands", "a face names a vertex out of range");
    if (!std::isfinite(P(v, 0)) || !std::isfinite(P(v, 1)) || !std::isfinite(P(v, 2))) return false;
  }
  const auto X = [&](int k) { return P(F(f, k), 0); };
  const auto Y = [&](int k) { return P(F(f, k), 1); };
  const double area2 = (X(1) - X(0)) * (Y(2) - Y(0)) - (X(2) - X(0)) * (Y(1) - Y(0));
  if (area2 == 0 || !std::isfinite(area2)) return false;
  if (area2 < 0) std::swap(c[1], c[2]);
  for (int k = 0; k < 3; ++k) {
    out.corner[k] = c[k];
    out.x[k] = X(c[k]);
    out.y[k] = Y(c[k]);
    out.z[k] = P(F(f, c[k]), 2);
  }
  const double x0 = std::min({out.x[0], out.x[1], out.x[2]}), x1 = std::max({out.x[0], out.x[1], out.x[2]});
  const double y0 = std::min({out.y[0], out.y[1], out.y[2]}), y1 = std::max({out.y[0], out.y[1], out.y[2]});
  // Centres x + 0.5 in [x0, x1]; clamped in double before the conversion (a far vertex is no UB).
  const auto lo = [](double v, int n) { return static_cast<int>(std::clamp(std::ceil(v - 0.5), 0.0, double(n))); };
  const auto hi = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v - 0.5), -1.0, double(n - 1))); };
  out.x_lo = lo(x0, width);
  out.x_hi = hi(x1, width);
  out.y_lo = lo(y0, height);
  out.y_hi = hi(y1, height);
  return out.x_lo <= out.x_hi && out.y_lo <= out.y_hi;
}

/// Draw one placed face into a band.
void draw_face(const PlacedFace& t, int f, RasterBand& band) {
  const int ya = std::max(t.y_lo, band.y0), yb = std::min(t.y_hi, band.y0 + band.rows - 1);
  bool own[3];
  for (int k = 0; k < 3; ++k) {  // edge k runs opposite vertex k: from vertex k+1 to k+2
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    own[k] = owns_edge(t.x[a], t.y[a], t.x[b], t.y[b]);
  }
  for (int y = ya; y <= yb; ++y) {
    const double py = y + 0.5;
    for (int x = t.x_lo; x <= t.x_hi; ++x) {
      const double px = x + 0.5;
      double w[3];
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        // Positive inside the positively oriented (placed) triangle.
        w[k] = (t.x[b] - t.x[a]) * (py - t.y[a]) - (t.y[b] - t.y[a]) * (px - t.x[a]);
        inside = w[k] > 0 || (w[k] == 0 && own[k]);
      }
      if (!inside) continue;
      // The weights sum to twice the area; their own sum normalises them (no division by a stale area).
      const double sum = w[0] + w[1] + w[2];
      if (!(sum != 0)) continue;
      const double b0 = w[0] / sum, b1 = w[1] / sum, b2 = w[2] / sum;
      const float z = static_cast<float>(b0 * t.z[0] + b1 * t.z[1] + b2 * t.z[2]);
      const size_t i = static_cast<size_t>(y - band.y0) * band.width + x;
      if (band.face[i] >= 0 && !(z < band.depth[i])) continue;  // nearer wins; a tie keeps the earlier face
      band.face[i] = f;
      band.depth[i] = z;
      float* out = &band.bary[3 * i];
      const double b[3] = {b0, b1, b2};
      for (int k = 0; k < 3; ++k) out[t.corner[k]] = static_cast<float>(b[k]);
    }
  }
}

}  // namespace

void rasterize_bands(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F, int width, int height,
                     const std::function<void(const RasterBand& band)>& shade) {
  if (width < 1 || height < 1 || P.cols() != 3 || F.cols() != 3)
    throw InternalError("rasterize_bands", "a picture size < 1 or matrices of the wrong width");
  const long nf = F.rows();
  std::vector<PlacedFace> placed(static_cast<size_t>(nf));
  std::vector<char> live(static_cast<size_t>(nf), 0);
  parallel_for(nf, 4096, [&](long b, long e) {
    for (long f = b; f < e; ++f) live[f] = place_face(P, F, f, width, height, placed[f]);
  });
  // Faces binned by band, in index order within each band (a counting sort: no order depends on threads).
  const int bands = (height + kRasterBandRows - 1) / kRasterBandRows;
  std::vector<long> start(static_cast<size_t>(bands) + 1, 0);
  for (long f = 0; f < nf; ++f)
    if (live[f])
      for (int b = placed[f].y_lo / kRasterBandRows; b <= placed[f].y_hi / kRasterBandRows; ++b) ++start[b + 1];
  for (int b = 0; b < bands; ++b) start[b + 1] += start[b];
  std::vector<int> binned(static_cast<size_t>(start[bands]));
  std::vector<long> fill(start.begin(), start.end() - 1);
  for (long f = 0; f < nf; ++f)
    if (live[f])
      for (int b = placed[f].y_lo / kRasterBandRows; b <= placed[f].y_hi / kRasterBandRows; ++b)
        binned[fill[b]++] = static_cast<int>(f);
  parallel_for(bands, 1, [&](long b0, long b1) {
    RasterBand band;
    band.width = width;
    for (long b = b0; b < b1; ++b) {
      band.y0 = static_cast<int>(b) * kRasterBandRows;
      band.rows = std::min(kRasterBandRows, height - band.y0);
      const size_t n = static_cast<size_t>(band.rows) * width;
      band.face.assign(n, -1);
      band.depth.assign(n, 0.0f);
      band.bary.assign(3 * n, 0.0f);
      for (long i = start[b]; i < start[b + 1]; ++i) draw_face(placed[binned[i]], binned[i], band);
      shade(band);
    }
  });
}

std::vector<int> rasterize_face_ids(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F, int width, int height) {
  std::vector<int> ids(static_cast<size_t>(width) * height, -1);
  rasterize_bands(P, F, width, height, [&](const RasterBand& band) {
    std::copy(band.face.begin(), band.face.end(), ids.begin() + static_cast<size_t>(band.y0) * width);
  });
  return ids;
}

}  // namespace deform
