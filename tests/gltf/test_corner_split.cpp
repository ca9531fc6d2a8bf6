// split_corners_by_uv: render vertices for per-corner texture coordinates, counted by hand on two
// triangles sharing an edge, with and without a seam along it.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "gltf/corner_split.hpp"

using namespace deform;

TEST_CASE("corner split: no seam keeps one render vertex per vertex; a seam edge doubles its two vertices") {
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 2, 1, 3;
  Eigen::MatrixXd uv(6, 2);
  uv << 0, 0, 1, 0, 0, 1,   // face 0
        0, 1, 1, 0, 1, 1;   // face 1: the shared vertices 1 and 2 with face 0's coordinates
  CornerSplit s = split_corners_by_uv(F, uv);
  CHECK(s.source == std::vector<int>{0, 1, 2, 3});
  CHECK(s.F == F);
  CHECK(s.uv.row(3) == Eigen::RowVector2d(1, 1));
  uv.row(3) << 0.5, 1;  // face 1 gives vertex 2 another coordinate: a seam through vertex 2
  uv.row(4) << 0.7, 0;  // and vertex 1
  s = split_corners_by_uv(F, uv);
  CHECK(s.source == std::vector<int>{0, 1, 2, 2, 1, 3});
  CHECK(s.F.row(1) == Eigen::RowVector3i(3, 4, 5));
  CHECK(s.uv.row(3) == Eigen::RowVector2d(0.5, 1));
  Eigen::MatrixXd V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  const Eigen::MatrixXd R = gather_rows(V, s.source);
  REQUIRE(R.rows() == 6);
  CHECK(R.row(3) == V.row(2));
  CHECK(R.row(4) == V.row(1));
  CHECK_THROWS_AS(split_corners_by_uv(F, Eigen::MatrixXd(5, 2)), InternalError);
}
