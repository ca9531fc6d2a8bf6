#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "raster/image.hpp"
#include "raster/warp_image.hpp"
#include "raster_test_util.hpp"

using namespace deform;
using namespace deform::test;

namespace {
WarpOptions frame(int w, int h, int n = 4) {
  WarpOptions o;
  o.width = w, o.height = h, o.supersamples = n;
  return o;
}

double max_diff(const Image& a, const Image& b) {
  REQUIRE(a.rgba.size() == b.rgba.size());
  double m = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) m = std::max(m, std::abs(double(a.rgba[i]) - b.rgba[i]));
  return m;
}

// Exact area of the unit pixel square [x,x+1]x[y,y+1] below the line through (0, c) with slope s
// (points with Y > c + s X, y down): the oracle for analytic coverage, by exact integration of the
// clamped height over X (piecewise linear, integrated with fine midpoint steps of exact form).
double area_under_line(int x, int y, double c, double s) {
  // integral over X in [x, x+1] of clamp(y + 1 - (c + s X), 0, 1): split at the kinks
  auto h = [&](double X) { return std::clamp(y + 1 - (c + s * X), 0.0, 1.0); };
  std::vector<double> knots = {double(x), x + 1.0};
  if (s != 0)
    for (double t : {(y + 1 - c) / s, (y - c) / s})
      if (t > x && t < x + 1) knots.push_back(t);
  std::sort(knots.begin(), knots.end());
  double area = 0;
  for (size_t i = 0; i + 1 < knots.size(); ++i)  // h is linear between knots: trapezoid rule is exact
    area += 0.5 * (h(knots[i]) + h(knots[i + 1])) * (knots[i + 1] - knots[i]);
  return area;
}
}  // namespace

TEST_CASE("an identity warp of a triangulated full-image rectangle reproduces the source exactly") {
  const Image src = read_image(skimage_image("astronaut.png"));
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  SECTION("two triangles") {
    V = grid_vertices(1, 1, src.width, src.height);
    F = grid_faces(1, 1, GridDiagonals::kCheckerboard);
  }
  SECTION("a 7 x 5 grid with alternating diagonals and jittered interior vertices") {
    V = grid_vertices(7, 5, src.width, src.height);
    F = grid_faces(7, 5, GridDiagonals::kCheckerboard);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-20, 20);
    for (int j = 1; j < 5; ++j)
      for (int i = 1; i < 7; ++i) V.row(j * 8 + i) += Eigen::RowVector2d(jitter(rng), jitter(rng));
  }
  const Image out = warp_image(src, V, V, F, frame(src.width, src.height));
  // the source itself is the oracle; coverage exactly 1 everywhere: no crack along any shared edge
  for (int i = 0; i < src.width * src.height; ++i) REQUIRE(out.rgba[4 * i + 3] == 1.0f);
  CHECK(max_diff(out, src) <= 1e-6);
}

TEST_CASE("a translation by whole pixels shifts the image exactly and leaves the rest transparent") {
  const Image src = read_image(skimage_image("chelsea.png"));
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  V = grid_vertices(6, 4, src.width, src.height);
  F = grid_faces(6, 4, GridDiagonals::kCheckerboard);
  Eigen::MatrixXd D = V;
  D.col(0).array() += 17;
  D.col(1).array() -= 9;
  const int W = 480, H = 310;
  const Image out = warp_image(src, V, D, F, frame(W, H));
  double worst = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int sx = x - 17, sy = y + 9;
      const bool inside = sx >= 0 && sx < src.width && sy >= 0 && sy < src.height;
      for (int c = 0; c < 4; ++c) {
        const double expect = inside ? src.pixel(sx, sy)[c] : 0.0;
        worst = std::max(worst, std::abs(out.pixel(x, y)[c] - expect));
      }
    }
  CHECK(worst <= 1e-6);
}

TEST_CASE("a uniform 2x scale-down averages 2x2 blocks; 3x follows a 3x3 box better than bilinear") {
  const Image src = read_image(skimage_image("camera.png"));  // 512 x 512
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  V = grid_vertices(3, 3, src.width, src.height);
  F = grid_faces(3, 3, GridDiagonals::kCheckerboard);
  {
    const Image out = warp_image(src, V, V / 2, F, frame(256, 256));
    // oracle: the 2x2 box filter of the source, computed here
    double worst = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) {
        double box = 0;
        for (int j = 0; j < 2; ++j)
          for (int i = 0; i < 2; ++i) box += 0.25 * src.pixel(2 * x + i, 2 * y + j)[0];
        worst = std::max(worst, std::abs(out.pixel(x, y)[0] - box));
      }
    CHECK(worst <= 1e-5);
  }
  {
    // 3x: between mip levels; compared loosely with a 3x3 box oracle, and against plain bilinear
    const int W = 170;
    WarpOptions o = frame(W, W);
    const Image filtered = warp_image(src, V, V / 3, F, o);
    o.filter = Filter::kBilinear;
    const Image aliased = warp_image(src, V, V / 3, F, o);
    double err_f = 0, err_b = 0;
    for (int y = 0; y < W; ++y)
      for (int x = 0; x < W; ++x) {
        double box = 0;
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) box += src.pixel(3 * x + i, 3 * y + j)[0] / 9.0;
        err_f += std::abs(filtered.pixel(x, y)[0] - box);
        err_b += std::abs(aliased.pixel(x, y)[0] - box);
      }
    err_f /= W * W, err_b /= W * W;
    INFO("mean |error| vs 3x3 box: mip " << err_f << ", bilinear " << err_b);
    CHECK(err_f < 0.02);
    CHECK(err_f < 0.75 * err_b);
  }
}

TEST_CASE("an anisotropic squeeze filters along the squeezed axis only") {
  // vertical stripes of period 2 squeezed 8x horizontally: the box oracle is a flat 0.5;
  // isotropic trilinear would blur too but so would a bilinear lookup alias to 0 or 1.
  Image src(256, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 256; ++x) {
      float* p = src.pixel(x, y);
      p[0] = p[1] = p[2] = static_cast<float>(x % 2), p[3] = 1;
    }
  Eigen::MatrixXd V(4, 2), D(4, 2);
  V << 0, 0, 256, 0, 256, 64, 0, 64;
  D << 0, 0, 32, 0, 32, 64, 0, 64;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  const Image out = warp_image(src, V, D, F, frame(32, 64));
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 32; ++x) REQUIRE(out.pixel(x, y)[0] == Approx(0.5).margin(1e-6));
}

TEST_CASE("coverage along a straight edge matches the exact covered area") {
  const Image white = constant_image(4, 4, 1, 1, 1, 1);
  SECTION("a vertical edge through pixel centres gives alpha 0.5 exactly") {
    Eigen::MatrixXd S(4, 2), D(4, 2);
    S << 0, 0, 4, 0, 4, 4, 0, 4;
    D << 2, 2, 10.5, 2, 10.5, 18, 2, 18;
    Eigen::MatrixXi F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    const Image out = warp_image(white, S, D, F, frame(20, 20));
    for (int y = 2; y < 18; ++y) {
      CHECK(out.pixel(10, y)[3] == 0.5f);
      CHECK(out.pixel(10, y)[0] == 0.5f);  // premultiplied
      CHECK(out.pixel(9, y)[3] == 1.0f);
      CHECK(out.pixel(11, y)[3] == 0.0f);
    }
  }
  SECTION("a slanted edge: per-pixel error below 1/N, mean far below") {
    // triangle below the line Y = c + s X across a 40 x 20 frame
    const double c = 3.3, s = 0.2718;
    Eigen::MatrixXd S(4, 2), D(4, 2);
    S << 0, 0, 4, 0, 4, 4, 0, 4;
    D << -1, c - s, 41, c + 41 * s, 41, 60, -1, 60;
    Eigen::MatrixXi F(2, 3);
    F << 0, 1, 2, 0, 2, 3;
    for (int n : {4, 16}) {
      const Image out = warp_image(white, S, D, F, frame(40, 20, n));
      double worst = 0, mean = 0;
      int edge = 0;
      for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x) {
          const double exact = area_under_line(x, y, c, s);
          const double err = std::abs(out.pixel(x, y)[3] - exact);
          worst = std::max(worst, err);
          if (exact > 0 && exact < 1) mean += err, ++edge;
        }
      mean /= edge;
      INFO("N = " << n << ": worst " << worst << ", mean " << mean << " over " << edge << " edge pixels");
      CHECK(edge >= 40);
      CHECK(worst <= 1.0 / n + 1e-9);
      CHECK(mean <= 0.4 / n);
    }
  }
}

TEST_CASE("no cracks and no double coverage inside an irregular mapped triangulation") {
  // interior vertices move (the map is not affine), the boundary stays the rectangle [10,90] x [5,65]:
  // every pixel inside must have coverage exactly 1, every pixel at most 1
  const Image white = constant_image(8, 8, 1, 1, 1, 1);
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  V = grid_vertices(13, 11, 80, 60);
  F = grid_faces(13, 11, GridDiagonals::kCheckerboard);
  Eigen::MatrixXd D = V;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-2.4, 2.4);
  for (int j = 1; j < 11; ++j)
    for (int i = 1; i < 13; ++i) D.row(j * 14 + i) += Eigen::RowVector2d(jitter(rng), jitter(rng));
  D.col(0).array() += 10.25;
  D.col(1).array() += 5.5;
  Eigen::MatrixXd S = V * (8.0 / 80.0);
  const Image out = warp_image(white, S, D, F, frame(100, 70));
  double total = 0;
  for (int y = 0; y < 70; ++y)
    for (int x = 0; x < 100; ++x) {
      const float a = out.pixel(x, y)[3];
      REQUIRE(a <= 1.0f);
      total += a;
      if (x >= 11 && x < 90 && y >= 6 && y < 65) REQUIRE(a == 1.0f);
    }
  CHECK(total == Approx(80.0 * 60.0).epsilon(1e-3));  // the mapped area, shoelace of the rectangle
}

TEST_CASE("where triangles overlap (a fold) the higher face index wins") {
  // source: left half red, right half green; both triangles map onto the same output square
  Image src(8, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) {
      float* p = src.pixel(x, y);
      p[x < 4 ? 0 : 1] = 1, p[3] = 1;
    }
  Eigen::MatrixXd S(6, 2), D(6, 2);
  S << 0, 0, 4, 0, 0, 4, 4, 0, 8, 0, 4, 4;
  D << 0, 0, 16, 0, 0, 16, 0, 0, 16, 0, 0, 16;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  Image out = warp_image(src, S, D, F, frame(16, 16));
  CHECK(out.pixel(3, 3)[1] == 1.0f);
  CHECK(out.pixel(3, 3)[0] == 0.0f);
  F << 3, 4, 5, 0, 1, 2;
  out = warp_image(src, S, D, F, frame(16, 16));
  CHECK(out.pixel(3, 3)[0] == 1.0f);
  CHECK(out.pixel(3, 3)[1] == 0.0f);
  // a flipped (clockwise) copy is drawn as well
  F.resize(1, 3);
  F << 0, 2, 1;
  out = warp_image(src, S, D, F, frame(16, 16));
  CHECK(out.pixel(3, 3)[3] == 1.0f);
}

TEST_CASE("warp_image gives byte-identical frames for 1, 2 and 3 threads") {
  const Image src = read_image(skimage_image("horse.png"));
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  V = grid_vertices(40, 30, src.width, src.height);
  F = grid_faces(40, 30, GridDiagonals::kCheckerboard);
  // a swirl about the centre: every triangle has its own Jacobian, some fold over their neighbours
  Eigen::MatrixXd D(V.rows(), 2);
  const double cx = src.width / 2.0, cy = src.height / 2.0;
  for (int i = 0; i < V.rows(); ++i) {
    const double dx = V(i, 0) - cx, dy = V(i, 1) - cy, r = std::hypot(dx, dy);
    const double a = 2.5 * std::exp(-r / 120.0);
    D(i, 0) = 0.6 * (cx + std::cos(a) * dx - std::sin(a) * dy) + 13.7;
    D(i, 1) = 0.6 * (cy + std::sin(a) * dx + std::cos(a) * dy) + 5.1;
  }
  const WarpOptions o = frame(257, 203);
  set_thread_count(1);
  const Image a = warp_image(src, V, D, F, o);
  set_thread_count(2);
  const Image b = warp_image(src, V, D, F, o);
  set_thread_count(3);
  const Image c = warp_image(src, V, D, F, o);
  set_thread_count(0);
  // reusing a dirty frame buffer gives the same bits
  Image reused = constant_image(o.width, o.height, 0.3f, 0.1f, 0.2f, 0.9f);
  warp_image_into(build_mip_pyramid(src), V, D, F, o, reused);
  CHECK(std::memcmp(a.rgba.data(), reused.rgba.data(), a.rgba.size() * sizeof(float)) == 0);
  double covered = 0;
  for (int i = 0; i < o.width * o.height; ++i) covered += a.rgba[4 * i + 3];
  CHECK(covered > 1000);
  REQUIRE(a.rgba.size() == b.rgba.size());
  CHECK(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(a.rgba.data(), c.rgba.data(), a.rgba.size() * sizeof(float)) == 0);
}

TEST_CASE("warp_image refuses bad meshes and options") {
  const Image src = constant_image(4, 4, 1, 1, 1, 1);
  Eigen::MatrixXd V(3, 2);
  V << 0, 0, 4, 0, 0, 4;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 3;
  CHECK_THROWS_AS(warp_image(src, V, V, F, frame(8, 8)), RuntimeFailure);
  F << 0, 1, 2;
  CHECK_THROWS_AS(warp_image(src, V, V, F, frame(0, 8)), RuntimeFailure);
  CHECK_THROWS_AS(warp_image(src, V, V, F, frame(8, 8, 0)), RuntimeFailure);
  Eigen::MatrixXd bad = V;
  bad(1, 0) = std::nan("");
  CHECK_THROWS_AS(warp_image(src, V, bad, F, frame(8, 8)), RuntimeFailure);
  bad(1, 0) = 1e9;
  CHECK_THROWS_AS(warp_image(src, V, bad, F, frame(8, 8)), RuntimeFailure);
  CHECK_THROWS_AS(warp_image(src, V, Eigen::MatrixXd(2, 2), F, frame(8, 8)), RuntimeFailure);
}

TEST_CASE("span rasterization owns exactly the samples a per-sample top-left test selects") {
  // Oracle: brute force over every sample with the edge functions in double, exact here because the
  // vertices lie on the 1/128-pixel grid (N = 4), and the top-left rule written out directly.
  const int N = 4, W = 70, H = 50;
  const Image white = constant_image(4, 4, 1, 1, 1, 1);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cx(-10 * 128, (W + 10) * 128), cy(-10 * 128, (H + 10) * 128);
  std::uniform_int_distribution<int> small(-3, 3);
  Eigen::MatrixXd S(3, 2);
  S << 0, 0, 4, 0, 0, 4;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::MatrixXd D(3, 2);
    for (int v = 0; v < 3; ++v) D.row(v) << cx(rng) / 128.0, cy(rng) / 128.0;
    if (trial % 3 == 1) D(1, 1) = D(0, 1) + small(rng) / 128.0;  // near-horizontal sliver edge
    if (trial % 3 == 2) D(2, 0) = D(0, 0) + small(rng) / 128.0;  // near-vertical sliver edge
    const Image out = warp_image(white, S, D, F, frame(W, H, N));
    // orient counter-clockwise in y-down screen terms, as warp_image does
    double X[3] = {D(0, 0), D(1, 0), D(2, 0)}, Y[3] = {D(0, 1), D(1, 1), D(2, 1)};
    const double area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area2 < 0) std::swap(X[1], X[2]), std::swap(Y[1], Y[2]);
    for (int py = 0; py < H; ++py)
      for (int px = 0; px < W; ++px) {
        int count = 0;
        for (int sy = 0; sy < N; ++sy)
          for (int sx = 0; sx < N; ++sx) {
            const double x = px + (sx + 0.5) / N, y = py + (sy + 0.5) / N;
            bool in = area2 != 0;
            for (int e = 0; e < 3 && in; ++e) {
              const int j = (e + 1) % 3;
              const double dx = X[j] - X[e], dy = Y[j] - Y[e];
              const double E = dx * (y - Y[e]) - dy * (x - X[e]);
              const bool top_left = dy > 0 || (dy == 0 && dx < 0);
              in = E > 0 || (E == 0 && top_left);
            }
            count += in;
          }
        INFO("trial " << trial << " pixel " << px << "," << py);
        REQUIRE(out.pixel(px, py)[3] == Approx(count / 16.0).margin(1e-7));
      }
  }
}

TEST_CASE("the filter footprint follows the singular values of the Jacobian") {
  // expected values from the definition: level = log2(s1 / n), n = ceil(s1 / s2 - 0.25) probes
  const double c = std::cos(0.7), s = std::sin(0.7);
  {
    const double J[4] = {3 * c, -3 * s, 3 * s, 3 * c};  // rotation by 0.7 rad, uniform shrink by 3
    const Footprint fp = make_footprint(J, 10, Filter::kAnisotropic, 8);
    CHECK(fp.probes == 1);
    CHECK(fp.level == 1);
    CHECK(fp.blend == Approx(std::log2(3.0) - 1));
  }
  {
    const double J[4] = {8 * c, -s, 8 * s, c};  // 8x along the rotated x axis, 1x across
    const Footprint fp = make_footprint(J, 10, Filter::kAnisotropic, 8);
    CHECK(fp.probes == 8);
    CHECK(fp.level == 0);
    CHECK(fp.blend == Approx(0).margin(1e-9));
    CHECK(std::atan2(fp.step_y, fp.step_x) == Approx(0.7).margin(1e-6));  // major axis direction
    CHECK(std::hypot(fp.step_x, fp.step_y) == Approx(1.0));               // s1 / n
    const Footprint tri = make_footprint(J, 10, Filter::kTrilinear, 8);
    CHECK(tri.probes == 1);
    CHECK(tri.level == 3);
  }
  {
    const double J[4] = {0.5, 0, 0, 0.5};  // magnification: bilinear on level 0
    const Footprint fp = make_footprint(J, 10, Filter::kAnisotropic, 8);
    CHECK(fp.probes == 1);
    CHECK(fp.level == 0);
    CHECK(fp.blend == 0);
  }
}

TEST_CASE("a huge triangle with vertices near the 2^20-pixel limit covers the frame exactly") {
  // int64 edge functions at the largest grid (N = 16, 1/512 pixel) and the largest coordinates allowed
  const Image white = constant_image(4, 4, 1, 1, 1, 1);
  Eigen::MatrixXd S(3, 2), D(3, 2);
  S << 0, 0, 4, 0, 0, 4;
  D << -1.0e6, -1.0e6, 1.04e6, -0.9e6, -0.95e6, 1.03e6;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const Image out = warp_image(white, S, D, F, frame(97, 61, 16));
  for (int i = 0; i < 97 * 61; ++i) REQUIRE(out.rgba[4 * i + 3] == 1.0f);
}

TEST_CASE("rotated and scaled warps of a linear ramp land on the exact mapped values") {
  // Oracle: bilinear lookups, box mip levels and symmetric anisotropic probes all reproduce a linear
  // function exactly, so away from the image border every output pixel must equal the ramp at the
  // pixel centre mapped back through the inverse similarity.
  const int S = 256;
  Image src(S, S);
  for (int y = 0; y < S; ++y)
    for (int x = 0; x < S; ++x) {
      float* p = src.pixel(x, y);
      p[0] = (x + 0.5f) / S, p[1] = (y + 0.5f) / S, p[2] = 0.25f, p[3] = 1;
    }
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  V = grid_vertices(9, 7, S, S);
  F = grid_faces(9, 7, GridDiagonals::kCheckerboard);
  for (double scale : {1.7, 0.37}) {
    for (double angle : {0.52, -1.1}) {
      const double c = std::cos(angle) * scale, s = std::sin(angle) * scale;
      const int W = static_cast<int>(S * scale * 1.5) + 4;
      const double t = W / 2.0;
      Eigen::MatrixXd D(V.rows(), 2);  // p = R (q - centre) + t
      for (int i = 0; i < V.rows(); ++i) {
        const double qx = V(i, 0) - S / 2.0, qy = V(i, 1) - S / 2.0;
        D.row(i) << t + c * qx - s * qy, t + s * qx + c * qy;
      }
      const Image out = warp_image(src, V, D, F, frame(W, W));
      double worst = 0;
      int checked = 0;
      const double margin = 2.0 / std::min(1.0, scale) + 1;  // filter support stays inside the image
      for (int y = 0; y < W; ++y)
        for (int x = 0; x < W; ++x) {
          const double px = x + 0.5 - t, py = y + 0.5 - t;
          const double det = c * c + s * s;
          const double qx = (c * px + s * py) / det + S / 2.0, qy = (-s * px + c * py) / det + S / 2.0;
          if (qx < margin || qy < margin || qx > S - margin || qy > S - margin) continue;
          REQUIRE(out.pixel(x, y)[3] == 1.0f);
          worst =
              std::max({worst, std::abs(out.pixel(x, y)[0] - qx / S), std::abs(out.pixel(x, y)[1] - qy / S)});
          ++checked;
        }
      INFO("scale " << scale << " angle " << angle << ": " << checked << " pixels, worst " << worst);
      CHECK(checked > 1000);
      CHECK(worst < 1e-6);
    }
  }
}
