// image_overlaps: whether a mapped triangulation covers some point twice, against a brute-force test
// of every pair of mapped triangles for overlapping interiors (support/mesh_cover.hpp: the second
// method, no boundary, no orientation argument).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

#include "planar_job/boundary_crossings.hpp"
#include "support/grid.hpp"
#include "support/mesh_cover.hpp"

using deform::boundary_crossings;
using deform::boundary_edges;
using deform::image_overlaps;
using deform_test::grid_faces;
using deform_test::grid_vertices;
using deform_test::covers_twice;

namespace {

bool overlaps(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F) {
  return image_overlaps(xy, F, boundary_crossings(xy, boundary_edges(F)));
}

/// The strip [0, 2 pi turns] x [1, 2] wrapped around the origin: (x, y) -> y e^{ix}, locally one-to-one
/// (no triangle turns over) and covering the annulus `turns` times.
Eigen::MatrixXd wrapped(const Eigen::MatrixXd& V, double turns) {
  Eigen::MatrixXd W(V.rows(), 2);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const std::complex<double> w = (1 + V(i, 1)) * std::exp(std::complex<double>(0, 2 * M_PI * turns * V(i, 0)));
    W.row(i) << w.real(), w.imag();
  }
  return W;
}

}  // namespace

TEST_CASE("image_overlaps agrees with a point-cover count: identity, mirror, wraps and a fold", "[overlaps]") {
  const Eigen::MatrixXi F = grid_faces(24, 3);
  const Eigen::MatrixXd V = grid_vertices(24, 3, 1.0, 1.0);
  // the identity and the mirror image: every point covered once at most
  CHECK(!covers_twice(V, F));
  CHECK_FALSE(overlaps(V, F));
  Eigen::MatrixXd M = V;
  M.col(0) *= -1;
  CHECK(!covers_twice(M, F));
  CHECK_FALSE(overlaps(M, F));
  // three quarters of a turn: one-to-one; one and a half turns: the ring is covered twice in part
  for (const double turns : {0.75, 1.5, 3.0}) {
    INFO("turns " << turns);
    const Eigen::MatrixXd W = wrapped(V, turns);
    const bool twice = covers_twice(W, F);
    CHECK(twice == (turns > 1));
    CHECK(overlaps(W, F) == twice);
  }
  // one interior vertex pushed across its neighbours: a few triangles turn over, the boundary stays
  // simple, and the turned triangles cover points the others cover too
  Eigen::MatrixXd D = V;
  const Eigen::Index inner = 1 * 25 + 12;  // vertex (12, 1)
  D(inner, 0) += 3.0 / 24;
  CHECK(boundary_crossings(D, boundary_edges(F)) == 0);
  CHECK(covers_twice(D, F));
  CHECK(overlaps(D, F));
}
