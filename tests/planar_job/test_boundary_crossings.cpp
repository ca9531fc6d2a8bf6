// boundary_crossings: the self-crossings of a mapped triangulation's boundary, on maps whose count is
// known by hand (identity, a rigid motion, a figure eight) and against an all-pairs count without the
// sweep on tangled boundaries.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "planar_job/boundary_crossings.hpp"
#include "support/grid.hpp"

using deform::boundary_crossings;
using deform_test::grid_faces;
using deform_test::grid_vertices;

namespace {

/// Every pair of boundary edges without a shared vertex, tested by the same orientation rule: the
/// second method, with no sweep and no ordering.
long all_pairs(const Eigen::MatrixXd& p, const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::pair<int, int>> e;
  for (const auto& [k, n] : uses)
    if (n == 1) e.push_back(k);
  const auto orient = [&](int a, int b, int c) {
    return (p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(b, 1) - p(a, 1)) * (p(c, 0) - p(a, 0));
  };
  long n = 0;
  for (size_t i = 0; i < e.size(); ++i)
    for (size_t j = i + 1; j < e.size(); ++j) {
      const auto [a, b] = e[i];
      const auto [c, d] = e[j];
      if (a == c || a == d || b == c || b == d) continue;
      if (orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0) ++n;
    }
  return n;
}

}  // namespace

TEST_CASE("a simple boundary image has no crossing: the identity and a rigid motion", "[crossings]") {
  const Eigen::MatrixXd V = grid_vertices(7, 4, 3.0, 2.0);
  const Eigen::MatrixXi F = grid_faces(7, 4);
  CHECK(boundary_crossings(V, deform::boundary_edges(F)) == 0);
  Eigen::Matrix2d R;
  R << std::cos(2.0), -std::sin(2.0), std::sin(2.0), std::cos(2.0);
  CHECK(boundary_crossings((V * R.transpose()).rowwise() + Eigen::RowVector2d(5, -3), deform::boundary_edges(F)) == 0);
}

TEST_CASE("a figure eight crosses once: (x, y) -> (x, (2x - 1)(y - 1/2)) on the unit square", "[crossings]") {
  // The bottom edge goes to y = -(2x - 1)/2 and the top edge to y = (2x - 1)/2: they cross at x = 1/2,
  // inside an edge (5 cells in x: no vertex there); the sides stay apart.
  const Eigen::MatrixXd V = grid_vertices(5, 3, 1.0, 1.0);
  Eigen::MatrixXd W = V;
  for (Eigen::Index i = 0; i < V.rows(); ++i) W(i, 1) = (2 * V(i, 0) - 1) * (V(i, 1) - 0.5);
  CHECK(boundary_crossings(W, deform::boundary_edges(grid_faces(5, 3))) == 1);
}

TEST_CASE("tangled boundaries: the sweep counts what all pairs count", "[crossings]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 0.4);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd V = grid_vertices(9, 6, 3.0, 2.0);
    const Eigen::MatrixXi F = grid_faces(9, 6);
    Eigen::MatrixXd W = V;
    for (Eigen::Index i = 0; i < W.size(); ++i) W(i) += n(rng);
    const long expected = all_pairs(W, F);
    CHECK(boundary_crossings(W, deform::boundary_edges(F)) == expected);
    if (trial == 0) CHECK(expected > 0);  // the noise does tangle the boundary
  }
}
