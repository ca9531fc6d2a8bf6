#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "mesh/bounding_box.hpp"

using namespace deform;

TEST_CASE("bounding-box diagonal: the closed form, non-finite rows skipped") {
  // Corners (1, 2, 3) and (4, 6, 15) with points inside: extents 3, 4, 12, diagonal 13.
  Eigen::MatrixXd V(4, 3);
  V << 1, 2, 3,  //
      4, 6, 15,  //
      2, 5, 7,   //
      3, 3, 3;
  CHECK(bounding_box_diagonal(V) == 13.0);
  Eigen::MatrixXd W(6, 3);
  W << V, Eigen::RowVector3d(std::numeric_limits<double>::quiet_NaN(), 100, 100),
      Eigen::RowVector3d(-std::numeric_limits<double>::infinity(), 0, 0);
  CHECK(bounding_box_diagonal(W) == 13.0);
  CHECK(bounding_box_diagonal(Eigen::MatrixXd(0, 3)) == 0.0);
  CHECK(bounding_box_diagonal(W.bottomRows(2)) == 0.0);  // no finite row
  CHECK(bounding_box_diagonal(V.topRows(1)) == 0.0);     // one point
  CHECK_THROWS_AS(bounding_box_diagonal(Eigen::MatrixXd::Zero(2, 2)), InternalError);
}

TEST_CASE("bounding-box diagonal is bitwise the colwise formula on finite positions") {
  // What lets a caller that wrote (max - min).norm() switch without changing a byte.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd V(1 + static_cast<int>(rng() % 200), 3);
    for (Eigen::Index i = 0; i < V.size(); ++i) V.data()[i] = u(rng) * std::pow(10.0, trial % 7 - 3);
    CHECK(bounding_box_diagonal(V) == (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm());
  }
}
