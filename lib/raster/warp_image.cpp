#include "raster/warp_image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace deform {
namespace {

using i64 = std::int64_t;

// Sample (k, l) of the supersampling grid sits at (32 k + 16, 32 l + 16) in units of 1/(32 N) pixel:
// the grid is uniform across pixel borders (so edge functions step by a constant) and every sample and
// every snapped vertex is an integer, which makes ownership exact: E_ab = -E_ba bit for bit.
constexpr int kStep = 32, kHalf = 16;
constexpr int kTile = 32;              // pixels per tile side: a 32x32x16 owner buffer stays in L2
constexpr double kMaxCoord = kMaxWarpCoordinate;

i64 floor_div(i64 a, i64 b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

struct Tri {
  i64 A[3], B[3], C[3];    // E_i(X, Y) = A X + B Y + C, >= 0 inside (bias folded into C)
  int kx0, kx1, ky0, ky1;  // owned sample index box, clipped to the frame; empty if kx0 > kx1
  double J[4], ox, oy;     // source = (ox, oy) + J * output
  Footprint fp;
};

void check_inputs(const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy, const Eigen::MatrixXi& F,
                  const WarpOptions& opt) {
  if (opt.width <= 0 || opt.height <= 0 || opt.width > (1 << 16) || opt.height > (1 << 16))
    throw RuntimeFailure("warp_image: output size " + std::to_string(opt.width) + "x" +
                         std::to_string(opt.height) + " is not in 1..65536");
  if (opt.supersamples < 1 || opt.supersamples > 16)
    throw RuntimeFailure("warp_image: supersamples must be in 1..16, not " +
                         std::to_string(opt.supersamples));
  if (src_uv.cols() != 2 || dst_xy.cols() != 2 || src_uv.rows() != dst_xy.rows())
    throw RuntimeFailure("warp_image: src_uv and dst_xy must both be #V by 2");
  if (F.size() > 0 && F.cols() != 3) throw RuntimeFailure("warp_image: F must be #F by 3");
  const long nv = dst_xy.rows();
  for (long i = 0; i < F.size(); ++i)
    if (F.data()[i] < 0 || F.data()[i] >= nv)
      throw RuntimeFailure("warp_image: face index " + std::to_string(F.data()[i]) +
                           " out of range (#V = " + std::to_string(nv) + ")");
  for (long v = 0; v < nv; ++v)
    for (int c = 0; c < 2; ++c) {
      const double d = dst_xy(v, c), s = src_uv(v, c);
      if (!std::isfinite(d) || !std::isfinite(s) || std::abs(d) > kMaxCoord)
        throw RuntimeFailure("warp_image: vertex " + std::to_string(v) +
                             " has a non-finite or out-of-range coordinate");
    }
}

// Snap, orient and bound one triangle; returns false if it covers no sample.
bool setup_tri(const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy, const int f[3], int N, int W,
               int H, int levels, const WarpOptions& opt, Tri& t) {
  const double q = kStep * N;
  i64 X[3], Y[3];
  int v[3] = {f[0], f[1], f[2]};
  for (int i = 0; i < 3; ++i) {
    X[i] = std::llround(dst_xy(v[i], 0) * q);
    Y[i] = std::llround(dst_xy(v[i], 1) * q);
  }
  const i64 area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  if (area2 == 0) return false;
  if (area2 < 0) {  // a flipped (folded) triangle is drawn too: orient it so that inside is E >= 0
    std::swap(X[1], X[2]);
    std::swap(Y[1], Y[2]);
    std::swap(v[1], v[2]);
  }
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    const i64 dx = X[j] - X[i], dy = Y[j] - Y[i];
    t.A[i] = -dy;
    t.B[i] = dx;
    // Top-left rule: a sample exactly on an edge belongs to the triangle for which the edge runs
    // downward (or leftward if horizontal). The neighbour across the edge sees it reversed, so exactly
    // one of the two owns the sample: no double coverage, no crack.
    const bool owns_ties = dy > 0 || (dy == 0 && dx < 0);
    t.C[i] = dy * X[i] - dx * Y[i] - (owns_ties ? 0 : 1);
  }
  const i64 xmin = std::min({X[0], X[1], X[2]}), xmax = std::max({X[0], X[1], X[2]});
  const i64 ymin = std::min({Y[0], Y[1], Y[2]}), ymax = std::max({Y[0], Y[1], Y[2]});
  t.kx0 = static_cast<int>(std::max<i64>(0, -floor_div(-(xmin - kHalf), kStep)));
  t.ky0 = static_cast<int>(std::max<i64>(0, -floor_div(-(ymin - kHalf), kStep)));
  t.kx1 = static_cast<int>(std::min<i64>(static_cast<i64>(W) * N - 1, floor_div(xmax - kHalf, kStep)));
  t.ky1 = static_cast<int>(std::min<i64>(static_cast<i64>(H) * N - 1, floor_div(ymax - kHalf, kStep)));
  if (t.kx0 > t.kx1 || t.ky0 > t.ky1) return false;

  // Affine map output -> source from the unsnapped coordinates: J = S D^-1.
  const double d1x = dst_xy(v[1], 0) - dst_xy(v[0], 0), d1y = dst_xy(v[1], 1) - dst_xy(v[0], 1);
  const double d2x = dst_xy(v[2], 0) - dst_xy(v[0], 0), d2y = dst_xy(v[2], 1) - dst_xy(v[0], 1);
  const double s1x = src_uv(v[1], 0) - src_uv(v[0], 0), s1y = src_uv(v[1], 1) - src_uv(v[0], 1);
  const double s2x = src_uv(v[2], 0) - src_uv(v[0], 0), s2y = src_uv(v[2], 1) - src_uv(v[0], 1);
  const double det = d1x * d2y - d2x * d1y;
  if (det == 0) return false;
  const double i00 = d2y / det, i01 = -d2x / det, i10 = -d1y / det, i11 = d1x / det;
  t.J[0] = s1x * i00 + s2x * i10;
  t.J[1] = s1x * i01 + s2x * i11;
  t.J[2] = s1y * i00 + s2y * i10;
  t.J[3] = s1y * i01 + s2y * i11;
  const double px = dst_xy(v[0], 0), py = dst_xy(v[0], 1);
  t.ox = src_uv(v[0], 0) - (t.J[0] * px + t.J[1] * py);
  t.oy = src_uv(v[0], 1) - (t.J[2] * px + t.J[3] * py);
  t.fp = make_footprint(t.J, levels, opt.filter, opt.max_anisotropy);
  return true;
}

/// The live faces binned into the tiles they touch, in face order (CSR), so that each tile draws its
/// faces in painter's order.
struct TileBins {
  int tiles_x = 0, tiles_y = 0;
  long ntiles = 0;
  int ts = 0;               ///< samples per tile side, kTile * N
  std::vector<long> start;  ///< ntiles + 1 offsets into bin
  std::vector<int> bin;     ///< face indices, per tile in increasing order
};

TileBins bin_faces(const std::vector<Tri>& tris, const std::vector<unsigned char>& live, int W, int H, int N) {
  TileBins tb;
  tb.tiles_x = (W + kTile - 1) / kTile;
  tb.tiles_y = (H + kTile - 1) / kTile;
  tb.ntiles = static_cast<long>(tb.tiles_x) * tb.tiles_y;
  tb.ts = kTile * N;
  const long nf = static_cast<long>(tris.size()), ntiles = tb.ntiles;
  const int ts = tb.ts, tiles_x = tb.tiles_x;
  tb.start.assign(ntiles + 1, 0);
  auto for_tiles = [&](const Tri& t, auto&& fn) {
    for (int ty = t.ky0 / ts; ty <= t.ky1 / ts; ++ty)
      for (int tx = t.kx0 / ts; tx <= t.kx1 / ts; ++tx) fn(static_cast<long>(ty) * tiles_x + tx);
  };
  for (long f = 0; f < nf; ++f)
    if (live[f]) for_tiles(tris[f], [&](long tile) { ++tb.start[tile + 1]; });
  for (long i = 0; i < ntiles; ++i) tb.start[i + 1] += tb.start[i];
  tb.bin.resize(tb.start[ntiles]);
  std::vector<long> fill(tb.start.begin(), tb.start.end() - 1);
  for (long f = 0; f < nf; ++f)
    if (live[f]) for_tiles(tris[f], [&](long tile) { tb.bin[fill[tile]++] = static_cast<int>(f); });
  return tb;
}

/// Clip the span [lo, hi] of one sample row to the half-line E(k) = A k + re >= 0 of one edge (A is
/// 32 times the edge's A), ke the tracked estimate of the crossing k* = -re / A. An empty span is
/// left with hi < lo.
void clip_to_edge(i64 A, i64 re, double ke, i64& lo, i64& hi) {
  // The early-outs test E exactly at the span ends, so an inexact k* (near-horizontal edges
  // make it huge) costs at most extra steps, never a wrong sample.
  if (A == 0) {
    if (re < 0) hi = lo - 1;
  } else if (A > 0) {  // E grows with k: inside for k >= k*
    if (A * lo + re >= 0) return;
    if (A * hi + re < 0) {
      hi = lo - 1;
      return;
    }
    i64 k = static_cast<i64>(std::ceil(std::clamp(ke, lo + 1.0, static_cast<double>(hi))));
    while (A * k + re < 0) ++k;         // stops at hi: E(hi) >= 0
    while (A * (k - 1) + re >= 0) --k;  // stops above lo: E(lo) < 0
    lo = k;
  } else {  // E falls with k: inside for k <= k*
    if (A * hi + re >= 0) return;
    if (A * lo + re < 0) {
      hi = lo - 1;
      return;
    }
    i64 k = static_cast<i64>(std::floor(std::clamp(ke, static_cast<double>(lo), hi - 1.0)));
    while (A * k + re < 0) --k;         // stops at lo: E(lo) >= 0
    while (A * (k + 1) + re >= 0) ++k;  // stops below hi: E(hi) < 0
    hi = k;
  }
}

/// One tile's place in the frame: its pixels [px0, px0 + pw) x [py0, py0 + ph) and their samples
/// [kx0, kx1] x [ky0, ky1].
struct TileFrame {
  int px0, py0, pw, ph, kx0, ky0, kx1, ky1;
};

/// Face f writes its index into the owner buffer (ts samples a row, the tile's sample (kx0, ky0) at
/// 0) at every sample of [ax, bx] x [ay, by] it owns: later faces overwrite, so the higher index wins.
void draw_face(const Tri& t, int f, int ax, int bx, int ay, int by, const TileFrame& tf, int ts, std::vector<int>& owner) {
  // The owned samples of a row form one span: intersect the three half-lines E_e(k) >= 0, with
  // E_e(k) = 32 A k + r exact in integers. The crossing k* = -r / 32A moves by -B/A per sample row:
  // track it in floating point (an int64 division per edge and row cost ~40 cycles), and make the
  // span exact by testing E in integers at its ends (rarely more than one step).
  i64 r[3], a32[3];
  double kd[3], dkd[3];
  for (int e = 0; e < 3; ++e) {
    const i64 Y0 = static_cast<i64>(ay) * kStep + kHalf;
    r[e] = t.B[e] * Y0 + t.C[e] + t.A[e] * kHalf;
    a32[e] = kStep * t.A[e];
    kd[e] = t.A[e] != 0 ? -static_cast<double>(r[e]) / static_cast<double>(a32[e]) : 0.0;
    dkd[e] = t.A[e] != 0 ? -static_cast<double>(t.B[e]) / static_cast<double>(t.A[e]) : 0.0;
  }
  for (int ky = ay; ky <= by; ++ky) {
    i64 lo = ax, hi = bx;
    for (int e = 0; e < 3; ++e) {
      const i64 A = a32[e], re = r[e];
      const double ke = kd[e];
      r[e] += kStep * t.B[e];
      kd[e] += dkd[e];
      if (lo > hi) continue;
      clip_to_edge(A, re, ke, lo, hi);
    }
    if (lo > hi) continue;
    int* row = owner.data() + static_cast<long>(ky - tf.ky0) * ts - tf.kx0;
    std::fill(row + lo, row + hi + 1, f);  // later faces overwrite: higher index wins
  }
}

/// The faces owning the N x N samples of tile pixel (x, y), and how many samples each owns, in the
/// order of their first sample (row by row). Returns their number (0: no face covers the pixel).
int pixel_owners(const std::vector<int>& owner, int x, int y, int N, int ts, int ids[256], int counts[256]) {
  int n = 0;
  const int* first = owner.data() + static_cast<long>(y * N) * ts + x * N;
  bool uniform = true;  // the common case inside a triangle: one owner for all samples
  for (int sy = 0; sy < N && uniform; ++sy)
    for (int sx = 0; sx < N; ++sx) uniform &= first[static_cast<long>(sy) * ts + sx] == first[0];
  if (uniform) {
    if (first[0] < 0) return 0;
    ids[0] = first[0], counts[0] = N * N, n = 1;
  }
  for (int sy = 0; sy < N && !uniform; ++sy) {
    const int* row = owner.data() + static_cast<long>(y * N + sy) * ts + x * N;
    for (int sx = 0; sx < N; ++sx) {
      const int f = row[sx];
      if (f < 0) continue;
      int k = 0;
      while (k < n && ids[k] != f) ++k;
      if (k == n) ids[n] = f, counts[n++] = 0;
      ++counts[k];
    }
  }
  return n;
}

/// Draws the tiles of one frame: every tile writes only its own pixels of `out`.
class TileRenderer {
 public:
  TileRenderer(const MipPyramid& mip, const std::vector<Tri>& tris, const TileBins& bins, int W, int H, int N, Image& out)
      : mip_(mip), tris_(tris), bins_(bins), W_(W), H_(H), N_(N), out_(out),
        inv_samples_(1.0f / static_cast<float>(N * N)) {}

  /// Clear tile `tile`, rasterize its faces into `owner` (ts^2 scratch) and shade its pixels.
  void draw(long tile, std::vector<int>& owner) const {
    const int N = N_;
    const int tx = static_cast<int>(tile % bins_.tiles_x), ty = static_cast<int>(tile / bins_.tiles_x);
    TileFrame tf;
    tf.px0 = tx * kTile;
    tf.py0 = ty * kTile;
    tf.pw = std::min(kTile, W_ - tf.px0);
    tf.ph = std::min(kTile, H_ - tf.py0);
    for (int y = 0; y < tf.ph; ++y) std::fill_n(out_.pixel(tf.px0, tf.py0 + y), 4 * tf.pw, 0.0f);
    if (bins_.start[tile] == bins_.start[tile + 1]) return;
    tf.kx0 = tf.px0 * N;
    tf.ky0 = tf.py0 * N;
    tf.kx1 = tf.kx0 + tf.pw * N - 1;
    tf.ky1 = tf.ky0 + tf.ph * N - 1;
    std::fill(owner.begin(), owner.end(), -1);
    for (long i = bins_.start[tile]; i < bins_.start[tile + 1]; ++i) {
      const int f = bins_.bin[i];
      const Tri& t = tris_[f];
      const int ax = std::max(t.kx0, tf.kx0), bx = std::min(t.kx1, tf.kx1);
      const int ay = std::max(t.ky0, tf.ky0), by = std::min(t.ky1, tf.ky1);
      if (ax > bx || ay > by) continue;
      draw_face(t, f, ax, bx, ay, by, tf, bins_.ts, owner);
    }
    resolve(tf, owner);
  }

 private:
  /// Shade each owning face once per pixel, weighted by its share of the samples.
  void resolve(const TileFrame& tf, const std::vector<int>& owner) const {
    const int N = N_;
    int ids[256], counts[256];
    for (int y = 0; y < tf.ph; ++y)
      for (int x = 0; x < tf.pw; ++x) {
        const int n = pixel_owners(owner, x, y, N, bins_.ts, ids, counts);
        if (n == 0) continue;
        const double cx = tf.px0 + x + 0.5, cy = tf.py0 + y + 0.5;
        float* d = out_.pixel(tf.px0 + x, tf.py0 + y);
        for (int k = 0; k < n; ++k) {
          const Tri& t = tris_[ids[k]];
          float c[4];
          sample_footprint(mip_, t.fp, t.ox + t.J[0] * cx + t.J[1] * cy, t.oy + t.J[2] * cx + t.J[3] * cy, c);
          const float w = counts[k] == N * N ? 1.0f : counts[k] * inv_samples_;
          for (int ch = 0; ch < 4; ++ch) d[ch] += w * c[ch];
        }
      }
  }

  const MipPyramid& mip_;
  const std::vector<Tri>& tris_;
  const TileBins& bins_;
  const int W_, H_, N_;
  Image& out_;
  const float inv_samples_;
};

}  // namespace

Image warp_image(const Image& src, const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy,
                 const Eigen::MatrixXi& F, const WarpOptions& opt) {
  check_inputs(src_uv, dst_xy, F, opt);
  if (opt.filter == Filter::kBilinear) {  // no pyramid needed
    MipPyramid mip;
    mip.levels.push_back(src);
    return warp_image(mip, src_uv, dst_xy, F, opt);
  }
  return warp_image(build_mip_pyramid(src), src_uv, dst_xy, F, opt);
}

Image warp_image(const MipPyramid& mip, const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy,
                 const Eigen::MatrixXi& F, const WarpOptions& opt) {
  Image out;
  warp_image_into(mip, src_uv, dst_xy, F, opt, out);
  return out;
}

void warp_image_into(const MipPyramid& mip, const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy,
                     const Eigen::MatrixXi& F, const WarpOptions& opt, Image& out) {
  check_inputs(src_uv, dst_xy, F, opt);
  if (mip.levels.empty() || mip.levels[0].width <= 0 || mip.levels[0].height <= 0)
    throw RuntimeFailure("warp_image: empty source image");
  const int W = opt.width, H = opt.height, N = opt.supersamples;
  const int levels = static_cast<int>(mip.levels.size());
  const long nf = F.rows();

  std::vector<Tri> tris(nf);
  std::vector<unsigned char> live(nf, 0);
  parallel_for(nf, 1024, [&](long b, long e) {
    for (long f = b; f < e; ++f) {
      const int idx[3] = {F(f, 0), F(f, 1), F(f, 2)};
      live[f] = setup_tri(src_uv, dst_xy, idx, N, W, H, levels, opt, tris[f]);
    }
  });
  const TileBins bins = bin_faces(tris, live, W, H, N);

  if (out.width != W || out.height != H || out.rgba.size() != static_cast<size_t>(W) * H * 4)
    out = Image(W, H);
  const TileRenderer renderer(mip, tris, bins, W, H, N, out);
  // Tiles are dealt round-robin to the workers (a shape often fills only part of the frame); every tile
  // writes only its own pixels, so the image does not depend on the thread count.
  const long ntiles = bins.ntiles;
  const long workers = std::max<long>(1, std::min<long>(thread_count(), ntiles));
  parallel_for(workers, 1, [&](long b, long e) {
    std::vector<int> owner(static_cast<size_t>(bins.ts) * bins.ts);
    for (long w = b; w < e; ++w)
      for (long tile = w; tile < ntiles; tile += workers) renderer.draw(tile, owner);
  });
}

}  // namespace deform
