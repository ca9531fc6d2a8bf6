// The preview rasterizer against oracles that do not share its code: pixel centres tested inside a
// triangle by a sign-of-area test of its own; an exact tiling (shared edges and a shared vertex on
// pixel centres counted once); depth order; Lambert's formula for a flat face; the camera's framing.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/parallel.hpp"
#include "preview/camera.hpp"
#include "preview/rasterize.hpp"
#include "preview/render_mesh.hpp"

using namespace deform;

namespace {

/// A point strictly inside triangle (a, b, c): the three sub-areas have the triangle's sign.
bool strictly_inside(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const auto area = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v, const Eigen::Vector2d& w) {
    return (v - u).x() * (w - u).y() - (v - u).y() * (w - u).x();
  };
  const double s = area(a, b, c);
  const double s1 = area(p, b, c) * s, s2 = area(a, p, c) * s, s3 = area(a, b, p) * s;
  return s1 > 0 && s2 > 0 && s3 > 0;
}

Eigen::MatrixXd points(std::initializer_list<std::array<double, 3>> rows) {
  Eigen::MatrixXd P(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::Index i = 0;
  for (const auto& r : rows) P.row(i++) << r[0], r[1], r[2];
  return P;
}

}  // namespace

TEST_CASE("rasterize: a triangle covers the pixel centres inside it, about its area") {
  const Eigen::MatrixXd P = points({{10.3, 12.7, 0}, {180.1, 40.2, 0}, {60.6, 170.9, 0}});
  for (int orient = 0; orient < 2; ++orient) {  // both orientations are drawn alike
    Eigen::MatrixXi F(1, 3);
    F << 0, 1 + orient, 2 - orient;
    const int W = 200, H = 190;
    const std::vector<int> ids = rasterize_face_ids(P, F, W, H);
    long count = 0, mismatches = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool in = strictly_inside({x + 0.5, y + 0.5}, P.row(0).head<2>(), P.row(1).head<2>(), P.row(2).head<2>());
        const bool covered = ids[static_cast<size_t>(y) * W + x] == 0;
        count += covered;
        mismatches += in != covered;
      }
    CHECK(mismatches == 0);  // no centre lies on an edge of this triangle: the rule cannot matter
    const Eigen::Vector2d a = P.row(0).head<2>(), b = P.row(1).head<2>(), c = P.row(2).head<2>();
    const double area = 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    const double perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
    // Only pixels the boundary passes through can differ from their covered fraction.
    CHECK(std::abs(count - area) <= std::sqrt(2.0) * perimeter + 4);
    CHECK(std::abs(count - area) / area < 0.01);
  }
}

TEST_CASE("rasterize: faces tiling a square cover each centre once, edges and the shared vertex on centres") {
  // Four triangles meeting at the pixel centre (30.5, 30.5); their diagonals run through centres.
  const Eigen::MatrixXd P = points({{10, 10, 0}, {51, 10, 0}, {51, 51, 0}, {10, 51, 0}, {30.5, 30.5, 0}});
  Eigen::MatrixXi F(4, 3);
  F << 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4;
  const int W = 64, H = 64;
  const std::vector<int> ids = rasterize_face_ids(P, F, W, H);
  long covered = 0;
  std::vector<long> per_face(4, 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const int f = ids[static_cast<size_t>(y) * W + x];
      const bool in_square = x >= 10 && x < 51 && y >= 10 && y < 51;
      CHECK((f >= 0) == in_square);
      if (f >= 0) {
        ++covered;
        ++per_face[f];
      }
    }
  CHECK(covered == 41 * 41);  // the union is the square: no centre lost, none drawn twice
  for (long c : per_face) CHECK(c > 300);
}

TEST_CASE("rasterize: the nearer face wins, whatever the face order; a tie keeps the lower index") {
  const int W = 40, H = 40;
  for (int order = 0; order < 2; ++order) {
    // Two triangles over the same pixels: one at depth 5, one at depth 1 (smaller is nearer).
    const double d0 = order == 0 ? 5 : 1, d1 = order == 0 ? 1 : 5;
    const Eigen::MatrixXd P = points({{2, 2, d0}, {38, 2, d0}, {2, 38, d0}, {3, 3, d1}, {37, 3, d1}, {3, 37, d1}});
    Eigen::MatrixXi F(2, 3);
    F << 0, 1, 2, 3, 4, 5;
    const std::vector<int> ids = rasterize_face_ids(P, F, W, H);
    CHECK(ids[10 * W + 10] == (order == 0 ? 1 : 0));
  }
  const Eigen::MatrixXd P = points({{2, 2, 3}, {38, 2, 3}, {2, 38, 3}});
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 2, 1;
  CHECK(rasterize_face_ids(P, F, W, H)[10 * W + 10] == 0);
}

TEST_CASE("rasterize: degenerate and non-finite faces cover nothing; far vertices are clipped") {
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd P = points({{1, 1, 0}, {5, 5, 0}, {9, 9, 0}, {inf, 0, 0}, {-1e9, -1e9, 0}, {1e9, 3, 0}, {3, 1e9, 0}});
  Eigen::MatrixXi F(3, 3);
  F << 0, 1, 2, 0, 1, 3, 4, 5, 6;
  const std::vector<int> ids = rasterize_face_ids(P, F, 16, 16);
  long by_degenerate = 0, by_far = 0;
  for (int id : ids) {
    by_degenerate += id == 0 || id == 1;
    by_far += id == 2;
  }
  CHECK(by_degenerate == 0);
  CHECK(by_far == 16 * 16);  // the huge triangle covers the whole picture
}

TEST_CASE("render_mesh: a flat-shaded face has Lambert's colour for its normal") {
  // A tilted triangle facing the viewer: normal n = normalise(1, 2, 3).
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::UnitX()).normalized(), t2 = n.cross(t1);
  TriMesh m;
  m.V.resize(3, 3);
  m.V.row(0) = (-t1 - t2).transpose();
  m.V.row(1) = (t1 - t2).transpose();
  m.V.row(2) = (2 * t2).transpose();
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  const Eigen::Vector3d e1 = m.V.row(1) - m.V.row(0), e2 = m.V.row(2) - m.V.row(0);
  if (e1.cross(e2).dot(n) < 0) m.F << 0, 2, 1;
  const Camera cam = frame_box(m.V.colwise().minCoeff(), m.V.colwise().maxCoeff(), 64, 64, CameraView{});
  PreviewOptions opt;
  opt.shading = Shading::kFlat;
  const Rgba8Image pic = render_mesh(m, cam, opt);
  const Eigen::Vector3d centroid = m.V.colwise().mean();
  const Eigen::Vector3d at = cam.project(centroid);
  const std::uint8_t* p = pic.pixel(static_cast<int>(at.x()), static_cast<int>(at.y()));
  // The light by its documented definition; the viewer is on +z (azimuth 0, elevation 0).
  const Eigen::Vector3d light = (-0.4 * Eigen::Vector3d::UnitX() + 0.5 * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).normalized();
  const double shade = 0.25 + 0.75 * std::max(0.0, n.dot(light));
  for (int c = 0; c < 3; ++c) CHECK(p[c] == std::lround(200 * shade));
  CHECK(p[3] == 255);
  // Background where no face is.
  CHECK(pic.pixel(0, 0)[0] == 255);
  // Seen from behind (azimuth 180) the other side is lit alike: n turned towards the viewer.
  CameraView back;
  back.azimuth = 180;
  const Camera cam2 = frame_box(m.V.colwise().minCoeff(), m.V.colwise().maxCoeff(), 64, 64, back);
  const Rgba8Image pic2 = render_mesh(m, cam2, opt);
  const Eigen::Vector3d at2 = cam2.project(centroid);
  const Eigen::Vector3d light2 = (-0.4 * cam2.right + 0.5 * cam2.up - cam2.forward).normalized();
  const double shade2 = 0.25 + 0.75 * std::max(0.0, (-n).dot(light2));
  CHECK(pic2.pixel(static_cast<int>(at2.x()), static_cast<int>(at2.y()))[0] == std::lround(200 * shade2));
}

TEST_CASE("camera: the default camera frames the box with the documented margin") {
  const Eigen::Vector3d lo(-1.5, 2, -7), hi(3.25, 9, 1);
  for (double az : {0.0, 30.0, 90.0, 200.0})
    for (double el : {0.0, 20.0, -45.0, 90.0}) {
      CameraView view;
      view.azimuth = az;
      view.elevation = el;
      const int W = 300, H = 200;
      const Camera c = frame_box(lo, hi, W, H, view);
      CHECK(std::abs(c.right.norm() - 1) < 1e-12);
      CHECK(std::abs(c.right.dot(c.up)) < 1e-12);
      CHECK((c.right.cross(c.up) + c.forward).norm() < 1e-12);  // right-handed, forward into the scene
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z());
        const Eigen::Vector3d s = c.project(p);
        x0 = std::min(x0, s.x());
        x1 = std::max(x1, s.x());
        y0 = std::min(y0, s.y());
        y1 = std::max(y1, s.y());
      }
      const double mx = 0.05 * W, my = 0.05 * H;
      CHECK(x0 >= mx - 1e-9);
      CHECK(x1 <= W - mx + 1e-9);
      CHECK(y0 >= my - 1e-9);
      CHECK(y1 <= H - my + 1e-9);
      // Tight along one axis, centred along both.
      CHECK(std::min(std::abs(x0 - mx), std::abs(y0 - my)) < 1e-9);
      CHECK(std::abs((x0 + x1) - W) < 1e-9);
      CHECK(std::abs((y0 + y1) - H) < 1e-9);
    }
}

TEST_CASE("camera: parse_camera_view accepts 2, 3 or 6 numbers and refuses the rest") {
  CameraView v;
  std::string why;
  CHECK(parse_camera_view("30,20", v, why));
  CHECK(v.azimuth == 30);
  CHECK(v.elevation == 20);
  CHECK(parse_camera_view("30,20,2,1,2,3", v, why));
  CHECK(v.zoom == 2);
  CHECK(v.target == Eigen::Vector3d(1, 2, 3));
  for (const char* bad : {"", "30", "1,2,3,4", "a,b", "1,2,0", "1,2,-1", "1,nan", "1,2,inf", "1,2x"}) {
    CameraView w;
    CHECK_FALSE(parse_camera_view(bad, w, why));
    CHECK(!why.empty());
  }
}

TEST_CASE("camera: broadside_view looks along the box's thinnest axis, so its widest side faces the viewer") {
  // For each thin axis, the camera's forward direction is that axis (either sign), and the two wide
  // axes span the picture.
  const Eigen::Vector3d lo(0, 0, 0);
  for (int thin = 0; thin < 3; ++thin) {
    Eigen::Vector3d hi(2, 3, 4);
    hi[thin] = 0.25;
    const Camera c = frame_box(lo, hi, 64, 64, broadside_view(lo, hi));
    INFO("thin axis " << thin);
    CHECK(std::abs(std::abs(c.forward[thin]) - 1.0) < 1e-12);
  }
  // Ties keep the preview's default (-z) when z is among the thinnest, and x before y otherwise.
  CHECK(broadside_view(lo, Eigen::Vector3d(1, 1, 1)).azimuth == 0);
  CHECK(broadside_view(lo, Eigen::Vector3d(1, 1, 1)).elevation == 0);
  CHECK(broadside_view(lo, Eigen::Vector3d(0.25, 0.25, 2)).azimuth == 90);
}
