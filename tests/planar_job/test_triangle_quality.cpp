// triangle_quality on triangulations whose folds and figures are counted by hand: a grid with one
// vertex dragged across two of its neighbours' edges, a mirrored grid (every triangle folded) and
// degenerate triangles (skipped or collapsed, never counted as folds).
#include <catch2/catch.hpp>

#include <cmath>

#include "planar_job/triangle_quality.hpp"
#include "support/grid.hpp"

using deform::triangle_quality;
using deform_test::grid_faces;
using deform_test::grid_vertices;

namespace {
// The distortion sigma_1 / sigma_2 of a 2x2 map from its Frobenius norm and determinant:
// sigma_1^2 + sigma_2^2 = |J|_F^2 and sigma_1 sigma_2 = |det J|, so K + 1/K = |J|_F^2 / |det J|.
double distortion(double frobenius2, double det) {
  const double s = frobenius2 / std::abs(det);
  return (s + std::sqrt(s * s - 4)) / 2;
}
}  // namespace

// The 2 x 2 grid of [0,2]^2 (9 vertices, 8 right triangles, cells cut along a-d); its centre vertex 4,
// at (1, 1), is dragged by d = (1.5, 0.2) to (2.5, 1.2). Only the 6 triangles around it change; on
// each, J = I + d g^T with g the gradient of vertex 4's hat function, so det J = 1 + g.d and
// |J|_F^2 = 2 + 2 g.d + |d|^2 |g|^2 (|d|^2 = 2.29):
//   triangle   g        det J   |J|_F^2
//   (0 1 4)   ( 0  1)    1.2     4.69
//   (0 4 3)   ( 1  0)    2.5     7.29
//   (1 5 4)   (-1  1)   -0.3     3.98    folded: 4 crossed the edge 1-5 (x > y + 1)
//   (3 4 7)   ( 1 -1)    2.3     9.18
//   (4 5 8)   (-1  0)   -0.5     1.29    folded: 4 crossed the edge 5-8 (x > 2)
//   (4 8 7)   ( 0 -1)    0.8     3.89
// and the two triangles away from vertex 4, (1 2 5) and (3 7 6), keep J = I.
TEST_CASE("triangle_quality counts the two triangles a dragged vertex folds, with their figures") {
  const Eigen::MatrixXd uv = grid_vertices(2, 2, 2, 2);
  const Eigen::MatrixXi F = grid_faces(2, 2);
  REQUIRE(F.rows() == 8);
  REQUIRE(uv.row(4) == Eigen::RowVector2d(1, 1));
  Eigen::MatrixXd xy = uv;
  xy.row(4) << 2.5, 1.2;
  const nlohmann::json q = triangle_quality(uv, xy, F);
  INFO(q.dump());
  CHECK(q["folds"].get<long>() == 2);
  CHECK(q["triangle_scale_min"].get<double>() == Approx(-std::sqrt(0.5)).epsilon(1e-12));
  CHECK(q["triangle_scale_max"].get<double>() == Approx(std::sqrt(2.5)).epsilon(1e-12));
  const double table[6][2] = {{4.69, 1.2}, {7.29, 2.5}, {3.98, -0.3}, {9.18, 2.3}, {1.29, -0.5}, {3.89, 0.8}};
  double kmax = 1, ksum = 2;  // the two identity triangles: K = 1
  for (const auto& t : table) {
    kmax = std::max(kmax, distortion(t[0], t[1]));
    ksum += distortion(t[0], t[1]);
  }
  CHECK(q["conformal_distortion_max"].get<double>() == Approx(kmax).epsilon(1e-10));
  CHECK(q["conformal_distortion_mean"].get<double>() == Approx(ksum / 8).epsilon(1e-10));
  // dragged back inside its star, the vertex folds nothing
  xy.row(4) << 1.4, 0.9;
  CHECK(triangle_quality(uv, xy, F)["folds"].get<long>() == 0);
}

TEST_CASE("triangle_quality counts every triangle of a mirrored grid as a fold") {
  const Eigen::MatrixXd uv = grid_vertices(3, 2, 3, 2);
  const Eigen::MatrixXi F = grid_faces(3, 2, deform_test::GridDiagonals::kCheckerboard);
  Eigen::MatrixXd xy = uv;
  xy.col(0) *= -1;  // x -> -x: a similarity reversing orientation, det J = -1 on every triangle
  const nlohmann::json q = triangle_quality(uv, xy, F);
  INFO(q.dump());
  CHECK(q["folds"].get<long>() == 12);
  CHECK(q["triangle_scale_min"].get<double>() == Approx(-1.0).epsilon(1e-12));
  CHECK(q["conformal_distortion_max"].get<double>() == Approx(1.0).epsilon(1e-12));
  CHECK(q["conformal_distortion_mean"].get<double>() == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("triangle_quality skips degenerate source triangles and does not count a collapse as a fold") {
  Eigen::MatrixXd uv(5, 2), xy(5, 2);
  uv << 0, 0, 1, 0, 0, 1, 2, 0, 3, 0;  // triangle (0 1 3) is a segment in the source
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 1, 3;
  xy = uv;
  xy.row(3) << 5, -7;  // the skipped triangle would fold here
  nlohmann::json q = triangle_quality(uv, xy, F);
  INFO(q.dump());
  CHECK(q["folds"].get<long>() == 0);
  CHECK(q["triangle_scale_min"].get<double>() == Approx(1.0).epsilon(1e-12));
  CHECK(q["conformal_distortion_mean"].get<double>() == Approx(1.0).epsilon(1e-12));
  xy.row(2) << 0.5, 0;  // triangle (0 1 2) collapsed onto its base: det J = 0
  q = triangle_quality(uv, xy, F);
  CHECK(q["folds"].get<long>() == 0);
  CHECK(q["triangle_scale_min"].get<double>() == 0.0);
  CHECK(q["conformal_distortion_max"].get<double>() > 1e12);  // sigma_2 = 0: unbounded
}
