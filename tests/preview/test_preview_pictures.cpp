// Whole pictures: the same bytes for 1 and 2 threads (and on a repeat); Gouraud differs from flat;
// edges drawn on the edges only; scalar colours from the palette; PNG bytes round-trip and repeat;
// the contact sheet's grid and its labels.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "preview/contact_sheet.hpp"
#include "preview/planar_preview.hpp"
#include "preview/render_mesh.hpp"
#include "preview/vertex_scalars.hpp"
#include "raster/image.hpp"
#include "support/scratch.hpp"

using namespace deform;
namespace fs = std::filesystem;

namespace {

/// A bumpy height field z = 0.2 sin(3x) cos(2y) over [-1, 1]^2, n x n vertices.
TriMesh bumpy_grid(int n) {
  TriMesh m;
  m.V.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1);
      m.V.row(j * n + i) << x, y, 0.2 * std::sin(3 * x) * std::cos(2 * y);
    }
  m.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      m.F.row(f++) << a, a + 1, a + n + 1;
      m.F.row(f++) << a, a + n + 1, a + n;
    }
  return m;
}

Camera camera_for(const TriMesh& m, int w, int h, double az = 25, double el = 30) {
  CameraView v;
  v.azimuth = az;
  v.elevation = el;
  return frame_box(m.V.colwise().minCoeff(), m.V.colwise().maxCoeff(), w, h, v);
}

}  // namespace

TEST_CASE("preview: the same bytes for 1 and 2 threads and on a repeat, every option on") {
  const TriMesh m = bumpy_grid(60);
  const Camera cam = camera_for(m, 320, 240);
  const Eigen::VectorXd s = m.V.col(2);
  for (const Shading sh : {Shading::kFlat, Shading::kGouraud}) {
    PreviewOptions opt;
    opt.shading = sh;
    opt.edges = true;
    opt.colour_bar = false;  // no font needed here; the bar is drawn after the bands (one thread)
    set_thread_count(1);
    const Rgba8Image one = render_mesh(m, cam, opt, &s);
    set_thread_count(2);
    const Rgba8Image two = render_mesh(m, cam, opt, &s);
    const Rgba8Image again = render_mesh(m, cam, opt, &s);
    set_thread_count(0);
    CHECK(one.rgba == two.rgba);
    CHECK(two.rgba == again.rgba);
  }
}

TEST_CASE("preview: Gouraud and flat differ on a curved surface and agree on its silhouette") {
  const TriMesh m = bumpy_grid(30);
  const Camera cam = camera_for(m, 200, 200);
  PreviewOptions flat, smooth;
  flat.shading = Shading::kFlat;
  PreviewStats a, b;
  const Rgba8Image pf = render_mesh(m, cam, flat, nullptr, &a);
  const Rgba8Image ps = render_mesh(m, cam, smooth, nullptr, &b);
  CHECK(a.covered_pixels == b.covered_pixels);
  CHECK(a.covered_pixels > 1000);
  CHECK(pf.rgba != ps.rgba);
}

TEST_CASE("preview: edges are drawn within half a pixel of the projected edges") {
  // Two triangles of a square seen head on, the diagonal x = y in pixels.
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  CameraView v;
  v.margin = 0;
  const Camera cam = frame_box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0), 100, 100, v);
  PreviewOptions opt;
  opt.edges = true;
  opt.edge_width = 1.2;  // threshold 0.6: no pixel centre lies at that distance from an edge here
  opt.lit = false;
  const Rgba8Image pic = render_mesh(m, cam, opt);
  long edge_px = 0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) {
      const bool edge = pic.pixel(x, y)[0] == opt.edge_colour[0];
      // Pixel centre's distance to the square's border or to the diagonal y = 100 - x (y down).
      const double cx = x + 0.5, cy = y + 0.5;
      const double d_border = std::min({cx, 100 - cx, cy, 100 - cy});
      const double d_diag = std::abs(cx + cy - 100) / std::sqrt(2.0);
      CHECK(edge == (std::min(d_border, d_diag) < 0.6));
      edge_px += edge;
      if (!edge) CHECK(pic.pixel(x, y)[0] == opt.surface[0]);
    }
  CHECK(edge_px > 300);
}

TEST_CASE("preview: unlit scalar colours are the palette's colour of the normalised value") {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  const Eigen::VectorXd s = Eigen::Vector4d(3, 3, 3, 3);  // constant: mid of the palette (t = 0.5)
  const Camera cam = frame_box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0), 50, 50, CameraView{});
  PreviewOptions opt;
  opt.lit = false;
  opt.colour_bar = false;
  const Rgba8Image pic = render_mesh(m, cam, opt, &s);
  const Rgb8 want = palette_colour(0.5, Palette::kViridis);
  for (int c = 0; c < 3; ++c) CHECK(pic.pixel(25, 25)[c] == want[c]);
  // A given range: value 3 in [1, 5] is t = 0.5 as well; in [3, 7] it is t = 0.
  opt.scalar_min = 3;
  opt.scalar_max = 7;
  const Rgba8Image low = render_mesh(m, cam, opt, &s);
  const Rgb8 want0 = palette_colour(0.0, Palette::kViridis);
  for (int c = 0; c < 3; ++c) CHECK(low.pixel(25, 25)[c] == want0[c]);
}

TEST_CASE("vertex scalars: distance and edge-length ratio against hand values") {
  TriMesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  const Eigen::MatrixXd scaled = 2.0 * m.V;
  const Eigen::VectorXd r = vertex_edge_length_ratio(m.V, scaled, m.F);
  for (int v = 0; v < 3; ++v) CHECK(r[v] == Approx(2.0).epsilon(1e-15));
  Eigen::MatrixXd moved = m.V;
  moved(1, 2) = 0.5;
  const Eigen::VectorXd d = vertex_distance(m.V, moved);
  CHECK(d[0] == 0);
  CHECK(d[1] == 0.5);
  // Vertex 1's edges: to 0 stretched from 1 to sqrt(1.25), to 2 from sqrt(2) to sqrt(2.25).
  const Eigen::VectorXd r2 = vertex_edge_length_ratio(m.V, moved, m.F);
  CHECK(r2[1] == Approx(0.5 * (std::sqrt(1.25) + std::sqrt(2.25) / std::sqrt(2.0))));
}

TEST_CASE("png: the written file reads back as the pixels, and a repeat gives the same bytes") {
  const fs::path dir = deform_test::fresh_dir("preview-png");
  Rgba8Image pic(7, 5);
  for (size_t i = 0; i < pic.rgba.size(); ++i) pic.rgba[i] = static_cast<std::uint8_t>((i * 37) % 256);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) pic.pixel(x, y)[3] = 255;  // opaque: read_image premultiplies
  write_png((dir / "a.png").string(), pic);
  write_png((dir / "b.png").string(), pic);
  CHECK(read_file_bytes((dir / "a.png").string()) == read_file_bytes((dir / "b.png").string()));
  const Image back = read_image((dir / "a.png").string());
  REQUIRE(back.width == 7);
  REQUIRE(back.height == 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      for (int c = 0; c < 4; ++c) CHECK(std::lround(255 * back.pixel(x, y)[c]) == pic.pixel(x, y)[c]);
  // A folder in the way: refused, naming it.
  fs::create_directories(dir / "folder.png");
  CHECK_THROWS_AS(write_png((dir / "folder.png").string(), pic), InputError);
}

TEST_CASE("contact sheet: the grid follows the frame count, labels mark their strips") {
  CHECK(contact_sheet_grid(1).columns == 1);
  CHECK(contact_sheet_grid(1).rows == 1);
  CHECK(contact_sheet_grid(2).columns == 2);
  CHECK(contact_sheet_grid(2).rows == 1);
  CHECK(contact_sheet_grid(4).columns == 2);
  CHECK(contact_sheet_grid(4).rows == 2);
  CHECK(contact_sheet_grid(5).columns == 3);
  CHECK(contact_sheet_grid(5).rows == 2);
  CHECK(contact_sheet_grid(10).columns == 4);
  CHECK(contact_sheet_grid(10).rows == 3);
  for (int n = 1; n <= 200; ++n) {
    const SheetGrid g = contact_sheet_grid(n);
    CHECK(g.columns * g.rows >= n);
    CHECK((g.columns - 1) * (g.columns - 1) < n);  // the smallest square's side
    CHECK(g.columns * (g.rows - 1) < n);           // no empty row
  }
  const int n = 5, w = 40, h = 30;
  std::vector<Rgba8Image> tiles;
  std::vector<std::string> labels;
  for (int i = 0; i < n; ++i) {
    tiles.emplace_back(w, h, static_cast<std::uint8_t>(40 * i), 100, 200, 255);
    labels.push_back(std::to_string(10 + i));
  }
  const Rgba8Image bare = contact_sheet(tiles, labels, false);
  const Rgba8Image sheet = contact_sheet(tiles, labels, true);
  REQUIRE(bare.width == sheet.width);
  long sw = 0, sh = 0;
  contact_sheet_size(n, w, h, sw, sh);
  CHECK(sheet.width == sw);
  CHECK(sheet.height == sh);
  const int label_h = contact_sheet_label_height(h);
  for (int i = 0; i < n; ++i) {
    int x0 = 0, y0 = 0;
    contact_sheet_tile_origin(n, w, h, i, x0, y0);
    // The tile is where the grid puts it, untouched by the label.
    CHECK(sheet.pixel(x0, y0)[0] == 40 * i);
    CHECK(sheet.pixel(x0 + w - 1, y0 + h - 1)[2] == 200);
    long differ = 0;
    for (int y = y0 + h; y < y0 + h + label_h; ++y)
      for (int x = x0; x < x0 + w; ++x) differ += sheet.pixel(x, y)[0] != bare.pixel(x, y)[0];
    CHECK(differ > 10);  // the label is drawn in its strip
  }
  // Outside the label strips the two sheets are the same.
  long outside = 0;
  for (int y = 0; y < sheet.height; ++y)
    for (int x = 0; x < sheet.width; ++x) {
      bool in_strip = false;
      for (int i = 0; i < n; ++i) {
        int x0 = 0, y0 = 0;
        contact_sheet_tile_origin(n, w, h, i, x0, y0);
        in_strip = in_strip || (x >= x0 && x < x0 + w && y >= y0 + h && y < y0 + h + label_h);
      }
      if (!in_strip) outside += std::memcmp(sheet.pixel(x, y), bare.pixel(x, y), 4) != 0;
    }
  CHECK(outside == 0);
}

TEST_CASE("preview: a texture lands the right way up (v up), texel centres exactly") {
  // A 2 x 2 texture: red, green on the top row; blue, white below (premultiplied, opaque).
  Image tex(2, 2);
  const float colours[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  for (int i = 0; i < 4; ++i) {
    float* p = tex.pixel(i % 2, i / 2);
    for (int c = 0; c < 3; ++c) p[c] = colours[i][c];
    p[3] = 1;
  }
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;  // y up in the world: (0, 1) is the picture's top left
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;
  Eigen::MatrixXd uv = m.V.leftCols(2);
  CameraView v;
  v.margin = 0;
  const Camera cam = frame_box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0), 40, 40, v);
  PreviewOptions opt;
  opt.lit = false;
  opt.uv = &uv;
  opt.texture = &tex;
  const Rgba8Image pic = render_mesh(m, cam, opt);
  // A corner pixel's centre is within half a texel of the picture's corner, where the bilinear sample
  // clamps to the corner texel: exactly its colour. Top left is texel (0, 0) only if v points up.
  const int corners[4][2] = {{0, 0}, {39, 0}, {0, 39}, {39, 39}};
  for (int i = 0; i < 4; ++i) {
    const std::uint8_t* p = pic.pixel(corners[i][0], corners[i][1]);
    for (int c = 0; c < 3; ++c) CHECK(p[c] == 255 * colours[i][c]);
  }
}

TEST_CASE("planar preview: a polyline covers the two pixel rows about its line and nothing else") {
  CameraView v;
  v.margin = 0;
  const Camera cam = frame_box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0), 40, 40, v);
  Rgba8Image pic(40, 40, 255, 255, 255, 255);
  Eigen::MatrixXd line(2, 3);
  line << 0, 0.5, 0, 1, 0.5, 0;  // world y = 0.5: picture y = 20, between rows 19 and 20
  draw_polyline(pic, cam, line, false, Rgb8{{200, 0, 0}});
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) CHECK((pic.pixel(x, y)[1] == 0) == (y == 19 || y == 20));
  // Far outside the picture: nothing drawn, no walk of 1e12 pixels.
  Rgba8Image blank(40, 40, 255, 255, 255, 255);
  line << 1e10, 1e10, 0, -1e10, 1e10, 0;
  draw_polyline(blank, cam, line, true, Rgb8{{200, 0, 0}});
  for (size_t i = 0; i < blank.rgba.size(); ++i) CHECK(blank.rgba[i] == 255);
}
