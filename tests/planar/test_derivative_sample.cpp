#include <catch2/catch.hpp>
#include <algorithm>

#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/derivative_sample.hpp"
#include "planar/quality.hpp"

using namespace deform;
using deform::test::cd;

TEST_CASE("derivative_sample_stride is the smallest stride that keeps at most max_points") {
  for (Eigen::Index max_points : {1, 3, 7, 100}) {
    for (Eigen::Index m = 0; m <= 1000; ++m) {
      const Eigen::Index stride = derivative_sample_stride(m, max_points);
      REQUIRE(stride >= 1);
      const Eigen::Index kept = (m + stride - 1) / stride;  // indices 0, stride, 2 stride, ... below m
      CHECK(kept <= max_points);
      if (stride > 1) CHECK((m + stride - 2) / (stride - 1) > max_points);  // one less keeps too many
      if (m <= max_points) CHECK(stride == 1);
    }
  }
  CHECK(derivative_sample_stride(kDerivativeSamples) == 1);
  CHECK(derivative_sample_stride(kDerivativeSamples + 1) == 2);
  CHECK_THROWS_AS(derivative_sample_stride(10, 0), InternalError);
}

TEST_CASE("derivative_sample_points: every stride-th point off the cage vertices, in order") {
  const Cage cage = make_cage(test::concave_points(), "concave");
  const Eigen::VectorXcd inner = test::points_inside(cage, 300, 0.5);
  // the cage vertices mixed in, as a triangulation of the cage has them
  Eigen::VectorXcd pts(inner.size() + cage.z.size());
  pts << cage.z, inner;
  for (Eigen::Index max_points : {1, 7, 299, 300, 1000}) {
    const Eigen::VectorXcd zo = derivative_sample_points(cage, pts, max_points);
    CHECK(zo.size() <= max_points);
    // the points off the vertices are exactly `inner`, in its order
    const Eigen::Index stride = derivative_sample_stride(inner.size(), max_points);
    REQUIRE(zo.size() == (inner.size() + stride - 1) / stride);
    for (Eigen::Index i = 0; i < zo.size(); ++i) CHECK(zo[i] == inner[i * stride]);
  }
  CHECK(points_off_vertices(cage, cage.z).size() == 0);
  CHECK(derivative_sample_points(cage, cage.z).size() == 0);
  CHECK_THROWS_AS(derivative_sample_points(cage, pts, 0), InternalError);
}
