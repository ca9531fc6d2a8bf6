#include <catch2/catch.hpp>
#include <cmath>

#include "core/constants.hpp"
#include "fixtures.hpp"
#include "planar/cage.hpp"

using namespace deform;
using deform::test::cd;

namespace {

Cage unit_square() {
  Eigen::VectorXcd z(4);
  z << cd(0, 0), cd(1, 0), cd(1, 1), cd(0, 1);
  return make_cage(z, "square");
}

}  // namespace

TEST_CASE("boundary_distance is the distance to the nearest edge, inside and outside") {
  const Cage sq = unit_square();
  CHECK(boundary_distance(sq, cd(0.3, 0.2)) == Approx(0.2));
  CHECK(boundary_distance(sq, cd(0.5, 0.5)) == Approx(0.5));
  CHECK(boundary_distance(sq, cd(2, 0.5)) == Approx(1.0));
  CHECK(boundary_distance(sq, cd(2, 2)) == Approx(std::sqrt(2.0)));  // nearest to a vertex
  CHECK(boundary_distance(sq, cd(0.5, 0)) == 0);
}

TEST_CASE("strictly_inside refuses the boundary, its 1e-9 band, the outside and non-finite points") {
  const Cage sq = unit_square();
  const double band = 1e-9 * cage_scale(sq);
  CHECK(strictly_inside(sq, cd(0.5, 0.5)));
  CHECK(strictly_inside(sq, cd(0.5, 10 * band)));
  CHECK_FALSE(strictly_inside(sq, cd(0.5, 0.5 * band)));  // inside, but within the band
  CHECK_FALSE(strictly_inside(sq, cd(0.5, 0)));           // on an edge
  CHECK_FALSE(strictly_inside(sq, cd(1, 1)));             // at a vertex
  CHECK_FALSE(strictly_inside(sq, cd(1.5, 0.5)));
  CHECK_FALSE(strictly_inside(sq, cd(NAN, 0.5)));
  CHECK_FALSE(strictly_inside(sq, cd(0.5, INFINITY)));
  // agrees with inside_cage away from the band, on a concave cage
  const Cage c = make_cage(test::concave_points(), "concave");
  const Eigen::VectorXcd pts = test::points_inside(c, 50, 1.0);
  for (Eigen::Index i = 0; i < pts.size(); ++i) CHECK(strictly_inside(c, pts[i]));
}

TEST_CASE("interior angles: pi/2 on a square, a reflex corner above pi, (n - 2) pi in all") {
  const Cage sq = unit_square();
  for (long v = 0; v < 4; ++v) {
    CHECK(interior_angle(sq.z, v) == Approx(kPi / 2));
    CHECK(turning_angle(sq.z, v) == Approx(kPi / 2));
    CHECK(interior_angle(sq.z, v) == kPi - turning_angle(sq.z, v));
  }
  const Cage c = make_cage(test::concave_points(), "concave");
  const long n = c.z.size();
  double interior = 0, turning = 0;
  int reflex = 0;
  for (long v = 0; v < n; ++v) {
    interior += interior_angle(c.z, v);
    turning += turning_angle(c.z, v);
    reflex += interior_angle(c.z, v) > kPi;
  }
  CHECK(interior == Approx((n - 2) * kPi));
  CHECK(turning == Approx(2 * kPi));  // a counter-clockwise simple polygon turns once
  CHECK(reflex >= 1);
  // the notch's corners (3, 1.2) and (2.2, 1.2) of concave_points are reflex: 3 pi / 2
  CHECK(interior_angle(c.z, 4) == Approx(1.5 * kPi));
  CHECK(interior_angle(c.z, 5) == Approx(1.5 * kPi));
}
