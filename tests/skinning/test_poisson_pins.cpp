// The vertices the Poisson stitch holds fixed (poisson_pins.hpp), by pin mode.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "skinning/poisson_pins.hpp"

using namespace deform;

TEST_CASE("fixed vertices: the whole root handle, or the first pin of each component in pin order") {
  // Vertices 0-3 in component 0, 4-6 in component 1.
  Eigen::VectorXi comp(7);
  comp << 0, 0, 0, 0, 1, 1, 1;
  const std::vector<int> pins = {5, 2, 6, 1};
  CHECK(poisson_fixed_vertices(comp, pins, PinMode::kRootHandle) == pins);
  CHECK(poisson_fixed_vertices(comp, pins, PinMode::kTranslation) == std::vector<int>{2, 5});
  CHECK_THROWS_AS(poisson_fixed_vertices(comp, {0, 3}, PinMode::kTranslation), InternalError);
}
