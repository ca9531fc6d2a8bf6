// The band rasterizer (rasterize.hpp).
#include "preview/rasterize.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace deform {
namespace {

/// A projected face ready for edge tests: vertices in an order of positive area, and per edge k
/// (opposite vertex k) the coefficients of its edge function w_k(x, y) = a_k x + b_k y + c_k,
/// positive inside.
struct PlacedFace {
  double z[3];
  double a[3], b[3], c[3];
  bool own[3];    ///< whether a centre with w_k == 0 is inside (the top-left rule)
  int corner[3];  ///< which of the face's vertices 0, 1, 2 each placed vertex is
  int x_lo, x_hi, y_lo, y_hi;  ///< pixel range, inclusive, clipped to the picture
};

/// The edge function of p -> q, w = (q - p) x (centre - p), computed from the endpoints in a fixed
/// order (the smaller (y, x) first) and negated for the other direction: the two faces sharing an edge
/// get exactly opposite values, so a centre on it is w == 0 for both and the antisymmetric rule below
/// gives it to exactly one (no gap, no pixel drawn twice, for any coordinates).
void edge_function(double px, double py, double qx, double qy, double& a, double& b, double& c, bool& own) {
  const bool swap = qy < py || (qy == py && qx < px);
  if (swap) {
    std::swap(px, qx);
    std::swap(py, qy);
  }
  const double dx = qx - px, dy = qy - py;
  a = -dy;
  b = dx;
  c = dy * px - dx * py;
  // The canonical direction runs down (dy > 0) or, level, to the right; the rule owns it reversed.
  own = swap;
  if (swap) {
    a = -a;
    b = -b;
    c = -c;
  }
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
  double x[3], y[3];
  for (int k = 0; k < 3; ++k) {
    out.corner[k] = c[k];
    x[k] = X(c[k]);
    y[k] = Y(c[k]);
    out.z[k] = P(F(f, c[k]), 2);
  }
  for (int k = 0; k < 3; ++k) {  // edge k runs from vertex k+1 to k+2
    const int s = (k + 1) % 3, t = (k + 2) % 3;
    edge_function(x[s], y[s], x[t], y[t], out.a[k], out.b[k], out.c[k], out.own[k]);
  }
  const double x0 = std::min({x[0], x[1], x[2]}), x1 = std::max({x[0], x[1], x[2]});
  const double y0 = std::min({y[0], y[1], y[2]}), y1 = std::max({y[0], y[1], y[2]});
  // Centres x + 0.5 in [x0, x1]; clamped in double before the conversion (a far vertex is no UB).
  const auto lo = [](double v, int n) { return static_cast<int>(std::clamp(std::ceil(v - 0.5), 0.0, double(n))); };
  const auto hi = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v - 0.5), -1.0, double(n - 1))); };
  out.x_lo = lo(x0, width);
  out.x_hi = hi(x1, width);
  out.y_lo = lo(y0, height);
  out.y_hi = hi(y1, height);
  return out.x_lo <= out.x_hi && out.y_lo <= out.y_hi;
}

inline bool inside(double w, bool own) { return w > 0 || (w == 0 && own); }

/// Draw one placed face into a band.
void draw_face(const PlacedFace& t, int f, RasterBand& band) {
  const int ya = std::max(t.y_lo, band.y0), yb = std::min(t.y_hi, band.y0 + band.rows - 1);
  for (int y = ya; y <= yb; ++y) {
    const double py = y + 0.5;
    const double r0 = t.b[0] * py + t.c[0], r1 = t.b[1] * py + t.c[1], r2 = t.b[2] * py + t.c[2];
    bool entered = false;
    int* face = &band.face[static_cast<size_t>(y - band.y0) * band.width];
    float* depth = &band.depth[static_cast<size_t>(y - band.y0) * band.width];
    float* bary = &band.bary[3 * static_cast<size_t>(y - band.y0) * band.width];
    // Skip to just before the row's run: centres with x + 0.5 > -r_k / a_k for the edges with a_k > 0.
    // Only where the scan starts: every pixel from there is still tested exactly.
    double start = t.x_lo;
    const double r[3] = {r0, r1, r2};
    for (int k = 0; k < 3; ++k)
      if (t.a[k] > 0) start = std::max(start, std::floor(-r[k] / t.a[k] - 0.5) - 1.0);
    const int x0 = static_cast<int>(std::min(start, static_cast<double>(t.x_hi) + 1.0));
    for (int x = x0; x <= t.x_hi; ++x) {
      const double px = x + 0.5;
      // Each w_k is evaluated the same way at every pixel (never accumulated): exact ties stay exact.
      const double w0 = t.a[0] * px + r0, w1 = t.a[1] * px + r1, w2 = t.a[2] * px + r2;
      if (!(inside(w0, t.own[0]) && inside(w1, t.own[1]) && inside(w2, t.own[2]))) {
        if (entered) break;  // a triangle's row is one run of pixels
        continue;
      }
      entered = true;
      const double sum = w0 + w1 + w2;  // twice the area: the weights' own sum normalises them
      if (!(sum > 0)) continue;
      const double b0 = w0 / sum, b1 = w1 / sum, b2 = w2 / sum;
      const float z = static_cast<float>(b0 * t.z[0] + b1 * t.z[1] + b2 * t.z[2]);
      if (face[x] >= 0 && !(z < depth[x])) continue;  // nearer wins; a tie keeps the earlier face
      face[x] = f;
      depth[x] = z;
      float* out = bary + 3 * static_cast<size_t>(x);
      out[t.corner[0]] = static_cast<float>(b0);
      out[t.corner[1]] = static_cast<float>(b1);
      out[t.corner[2]] = static_cast<float>(b2);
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
      band.face.assign(n, -1);  // depth and weights are read only where a face is
      band.depth.resize(n);
      band.bary.resize(3 * n);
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
