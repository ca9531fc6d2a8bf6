#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/parallel.hpp"
#include "diff/mesh_diff.hpp"
#include "diff/triangle_tree.hpp"
#include "support/grid.hpp"
#include "mesh/mesh_io.hpp"

using namespace deform;
using deform_test::grid_mesh;

/// Independent point-triangle distance: projection onto the plane if it falls inside (by the signs
/// of the three sub-triangle normals), else the nearest of the three segments.
static double reference_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c) {
  auto seg = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& t) {
    const Eigen::Vector3d d = t - s;
    double u = (p - s).dot(d) / d.squaredNorm();
    u = std::min(1.0, std::max(0.0, u));
    return (s + u * d - p).norm();
  };
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  const Eigen::Vector3d q = p - n * (p - a).dot(n);
  const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return std::abs((p - a).dot(n));
  return std::min({seg(a, b), seg(b, c), seg(c, a)});
}

static double brute_one_sided(const TriMesh& from, const TriMesh& to, long samples) {
  double best = 0;
  for (long i = 0; i < samples; ++i) {
    double d = INFINITY;
    for (Eigen::Index f = 0; f < to.F.rows(); ++f)
      d = std::min(d, reference_distance(from.V.row(i), to.V.row(to.F(f, 0)), to.V.row(to.F(f, 1)),
                                         to.V.row(to.F(f, 2))));
    best = std::max(best, d);
  }
  return best;
}

TEST_CASE("closest point on a triangle matches the plane/segment reference in every region") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2, 2);
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0.2), c(0.3, 1, -0.1);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p(U(rng), U(rng), U(rng));
    const double d = (closest_point_on_triangle(p, a, b, c) - p).norm();
    REQUIRE(d == Approx(reference_distance(p, a, b, c)).margin(1e-12));
  }
  // a degenerate (collinear) triangle gives a finite distance to its segment
  const Eigen::Vector3d p(0.5, 1, 0);
  CHECK((closest_point_on_triangle(p, a, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)) - p).norm() ==
        Approx(1.0));
}

TEST_CASE("the AABB tree finds the same distances as brute force on a real mesh") {
  const TriMesh hand = read_mesh(std::string(DEFORM_DATA) + "/skinning/hand/rest.obj");
  const TriangleTree tree(hand.V, hand.F);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(U(rng) * 0.6, U(rng), U(rng) * 0.3);
    double brute = INFINITY;
    for (Eigen::Index f = 0; f < hand.F.rows(); ++f)
      brute = std::min(brute, reference_distance(p, hand.V.row(hand.F(f, 0)), hand.V.row(hand.F(f, 1)),
                                                 hand.V.row(hand.F(f, 2))));
    REQUIRE(std::sqrt(tree.squared_distance(p)) == Approx(brute).margin(1e-12));
  }
}

TEST_CASE("one vertex moved by 0.25 gives the closed-form figures") {
  // 8 x 8 grid, interior vertex (3, 4) lifted by 0.25 (exact in binary)
  const int n = 8;
  const TriMesh a = grid_mesh(n, n, n, n);
  TriMesh b = a;
  const long k = 4 * (n + 1) + 3;
  b.V(k, 2) += 0.25;
  const MeshDiff d = diff_meshes(a, b);
  const double nv = a.V.rows();
  CHECK(d.counts_equal);
  CHECK(d.topology_equal);
  CHECK(d.nan_count == 0);
  CHECK(d.max == 0.25);
  CHECK(d.worst_vertex == k);
  CHECK(d.mean == Approx(0.25 / nv).epsilon(1e-14));
  CHECK(d.rms == Approx(0.25 / std::sqrt(nv)).epsilon(1e-14));
  CHECK(d.max_rel_bbox == Approx(0.25 / std::sqrt(2.0 * n * n)).epsilon(1e-14));
  CHECK(d.over_fail == 1);
  // Hausdorff: the lifted vertex is 0.25 above the plane of A (its projection is inside A); every
  // vertex of A is at most 0.25 from B. Brute force with the independent distance agrees.
  CHECK(d.hausdorff == Approx(0.25).epsilon(1e-14));
  CHECK(
      d.hausdorff ==
      Approx(std::max(brute_one_sided(a, b, a.V.rows()), brute_one_sided(b, a, b.V.rows()))).epsilon(1e-12));
  // the steepest tent face has the lifted vertex at its right angle: tan = sqrt(2) * 0.25 / 1
  CHECK(d.normal_deviation_deg == Approx(std::atan(std::sqrt(2.0) * 0.25) * 180 / M_PI).epsilon(1e-12));
}

TEST_CASE("Hausdorff of a real mesh against a displaced copy agrees with brute force") {
  const TriMesh a = read_mesh(std::string(DEFORM_DATA) + "/skinning/hand/rest.obj");
  TriMesh b = a;
  for (Eigen::Index i = 0; i < b.V.rows(); ++i) b.V(i, 0) += 0.002 * std::sin(37.0 * b.V(i, 1));
  // one-sided tree distance over the first 300 vertices vs brute force over all faces
  TriMesh a300 = a;
  a300.V = a.V.topRows(300);
  a300.F.resize(0, 3);
  CHECK(one_sided_distance(a300, b) == Approx(brute_one_sided(a, b, 300)).margin(1e-14));
}

TEST_CASE("different counts, different faces and NaN vertices are reported") {
  const TriMesh a = grid_mesh(4, 4, 4, 4);
  TriMesh fewer = grid_mesh(3, 3, 3, 3);
  const MeshDiff c = diff_meshes(a, fewer);
  CHECK(!c.counts_equal);
  CHECK(std::isnan(c.max));
  CHECK(std::isnan(c.normal_deviation_deg));
  CHECK(c.hausdorff == Approx(std::sqrt(2.0)));  // corner (4,4) of grid 4 is sqrt 2 from (3,3)
  TriMesh flipped = a;
  flipped.F.row(0) = a.F.row(0).reverse();
  const MeshDiff t = diff_meshes(a, flipped);
  CHECK(t.counts_equal);
  CHECK(!t.topology_equal);
  CHECK(t.max == 0);
  TriMesh bad = a;
  bad.V(2, 1) = NAN;
  const MeshDiff nn = diff_meshes(a, bad);
  CHECK(nn.nan_count == 1);
  CHECK(nn.max == 0);  // the NaN vertex is excluded from the figures, counted instead
  CHECK(nn.over_fail == 1);
  CHECK(std::isfinite(nn.hausdorff));
}

TEST_CASE("mesh diff figures do not depend on the thread count") {
  // docs/DESIGN.md section 5: runs are deterministic for any thread count
  const TriMesh a = read_mesh(std::string(DEFORM_DATA) + "/skinning/hand/rest.obj");
  TriMesh b = a;
  for (Eigen::Index i = 0; i < b.V.rows(); ++i) b.V(i, 2) += 0.001 * std::cos(11.0 * b.V(i, 0));
  deform::set_thread_count(1);
  const MeshDiff one = diff_meshes(a, b);
  deform::set_thread_count(3);
  const MeshDiff three = diff_meshes(a, b);
  deform::set_thread_count(0);
  CHECK(one.hausdorff == three.hausdorff);
  CHECK(one.max == three.max);
  CHECK(one.rms == three.rms);
  CHECK(one.normal_deviation_deg == three.normal_deviation_deg);
  CHECK(one.hausdorff > 0);
}
