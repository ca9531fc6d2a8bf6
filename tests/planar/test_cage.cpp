#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/cage.hpp"

using namespace deform;
using deform::test::cd;

namespace {
/// The message of the InputError thrown by make_cage(points), or "" if it accepted them.
std::string refusal(const Eigen::VectorXcd& points) {
  try {
    make_cage(points, "job.json");
  } catch (const InputError& e) {
    CHECK(e.exit_code() == kExitBadJob);
    return e.what();
  }
  return "";
}
bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("a counter-clockwise cage is kept as given") {
  const Eigen::VectorXcd p = test::concave_points();
  const Cage c = make_cage(p, "job.json");
  CHECK_FALSE(c.was_clockwise);
  CHECK(c.z == p);
  CHECK(signed_area(c.z) > 0);
}

TEST_CASE("a clockwise cage is reversed, and keyframe cages and indices follow the same reversal") {
  const Eigen::VectorXcd ccw = test::concave_points();
  const Eigen::VectorXcd cw = ccw.reverse();
  const Cage c = make_cage(cw, "job.json");
  CHECK(c.was_clockwise);
  CHECK(signed_area(c.z) > 0);
  CHECK(c.z == ccw);
  // a target given in the input (clockwise) order lands vertex-for-vertex on the reoriented source
  Eigen::VectorXcd target = 2.0 * cw;
  const Eigen::VectorXcd t = orient_like(c, target);
  for (int i = 0; i < cw.size(); ++i) {
    CHECK(t[cage_index(c, i)] == target[i]);
    CHECK(c.z[cage_index(c, i)] == cw[i]);
  }
  CHECK_THROWS_AS(orient_like(c, Eigen::VectorXcd::Zero(3)), InternalError);
}

TEST_CASE("the giraffe-like test polygon is a valid simple cage") {
  const Cage c = make_cage(test::giraffe_points(), "giraffe");
  CHECK(c.z.size() == 22);
  CHECK(signed_area(c.z) > 0);
}

TEST_CASE("bad cages are refused naming the vertices or edges at fault") {
  Eigen::VectorXcd two(2);
  two << cd(0, 0), cd(1, 0);
  CHECK(has(refusal(two), "at least 3"));
  CHECK(has(refusal(two), "job.json: "));

  Eigen::VectorXcd nan = test::concave_points();
  nan[4] = cd(std::nan(""), 1);
  CHECK(has(refusal(nan), "vertex 4 is not a finite number"));

  Eigen::VectorXcd zero_edge = test::concave_points();
  zero_edge[6] = zero_edge[5];
  CHECK(has(refusal(zero_edge), "edge 5-6 has zero length"));

  Eigen::VectorXcd repeated(5);  // vertex 3 revisits vertex 1: the polygon touches itself there
  repeated << cd(0, 0), cd(2, 0), cd(2, 2), cd(2, 0), cd(0, 2);
  const std::string r = refusal(repeated);
  CHECK(has(r, "vertices 1 and 3 are repeated"));

  Eigen::VectorXcd line(4);
  line << cd(0, 0), cd(1, 1), cd(2, 2), cd(3, 3);
  CHECK(has(refusal(line), "zero area"));

  Eigen::VectorXcd bowtie(4);  // edges 0-1 and 2-3 cross
  bowtie << cd(0, 0), cd(3, 3), cd(3, 0), cd(0, 1);
  CHECK(has(refusal(bowtie), "self-intersecting: edge 0-1 meets edge 2-3"));

  // A symmetric bow-tie's two loops cancel: zero signed area, but its vertices are not collinear.
  Eigen::VectorXcd symmetric_bowtie(4);
  symmetric_bowtie << cd(0, 0), cd(2, 2), cd(2, 0), cd(0, 2);
  CHECK(has(refusal(symmetric_bowtie), "self-intersecting: edge 0-1 meets edge 2-3"));
  CHECK_FALSE(has(refusal(symmetric_bowtie), "collinear"));

  Eigen::VectorXcd touching(6);  // vertex 4 lies on edge 0-1 without being a vertex of it
  touching << cd(0, 0), cd(4, 0), cd(4, 3), cd(2, 3), cd(2, 0), cd(0, 3);
  CHECK(has(refusal(touching), "self-intersecting"));
  CHECK(has(refusal(touching), "edge 0-1"));

  Eigen::VectorXcd foldback(4);  // the polygon runs back along its own edge 1-2
  foldback << cd(0, 0), cd(3, 0), cd(1, 0), cd(1, 2);
  CHECK(has(refusal(foldback), "fold back"));
}

TEST_CASE("inside_cage agrees with the known interior of a concave cage") {
  const Cage c = make_cage(test::concave_points(), "");
  Eigen::VectorXcd p(4);
  const auto at = [](double x, double y) { return cd(x, y) * 37.0 + cd(12, -5); };
  p << at(1, 1), at(2.6, 2.5) /* in the notch, outside */, at(3.5, 2), at(4, 1.5) /* on an edge */;
  const auto in = inside_cage(c, p);
  CHECK(in[0]);
  CHECK_FALSE(in[1]);
  CHECK(in[2]);
  CHECK(in[3]);
}
