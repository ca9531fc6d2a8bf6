#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/constants.hpp"
#include "core/parallel.hpp"
#include "fixtures.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/coordinate_field.hpp"
#include "planar/map_points.hpp"
#include "planar/quality.hpp"
#include "planar/szego.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using deform::test::cd;

namespace {
double cross(cd a, cd b) { return a.real() * b.imag() - a.imag() * b.real(); }

/// A serpentine polygon: three 40 px channels joined by alternating bends (strongly concave).
Eigen::VectorXcd serpentine_points() {
  Eigen::VectorXcd z(12);
  z << cd(0, 0), cd(300, 0), cd(300, 120), cd(60, 120), cd(60, 160), cd(300, 160), cd(300, 200), cd(0, 200),
      cd(0, 80), cd(240, 80), cd(240, 40), cd(0, 40);
  return z;
}

/// Checks a mesh of the cage interior against geometry computed independently of the mesher.
void check_mesh(const Cage& cage, const PlanarMesh& mesh, double h) {
  const long n = cage.z.size();
  REQUIRE(mesh.z.size() > n);
  CHECK(mesh.z.head(n) == cage.z);  // cage vertices first, in cage order
  double area = 0, min_angle = 180;
  std::map<std::pair<int, int>, int> edge_count;
  for (long f = 0; f < mesh.F.rows(); ++f) {
    const cd a = mesh.z[mesh.F(f, 0)], b = mesh.z[mesh.F(f, 1)], c = mesh.z[mesh.F(f, 2)];
    const double A = 0.5 * cross(b - a, c - a);
    REQUIRE(A > 0);  // counter-clockwise, no degenerate triangle
    area += A;
    for (int k = 0; k < 3; ++k) {
      const int u = mesh.F(f, k), v = mesh.F(f, (k + 1) % 3);
      CHECK(std::abs(mesh.z[u] - mesh.z[v]) <= h * (1 + 1e-9));
      ++edge_count[{std::min(u, v), std::max(u, v)}];
      const cd p = mesh.z[u], q = mesh.z[v], r = mesh.z[mesh.F(f, (k + 2) % 3)];
      min_angle = std::min(min_angle, std::abs(std::arg((q - p) / (r - p))) * 180 / kPi);
    }
  }
  // the mesh covers exactly the cage: equal area, and every boundary edge lies on a cage edge
  CHECK(area == Approx(signed_area(cage.z)).epsilon(1e-9));
  int boundary_edges = 0;
  for (const auto& [e, count] : edge_count) {
    REQUIRE(count <= 2);
    if (count == 2) continue;
    ++boundary_edges;
    const cd p = mesh.z[e.first], q = mesh.z[e.second];
    bool on_cage = false;
    for (long j = 0; j < n && !on_cage; ++j) {
      const cd a = cage.z[j], b = cage.z[(j + 1) % n];
      const double tol = 1e-9 * std::abs(b - a);
      on_cage = std::abs(cross(b - a, p - a)) / std::abs(b - a) < tol && std::abs(cross(b - a, q - a)) / std::abs(b - a) < tol;
    }
    CHECK(on_cage);
  }
  // Euler characteristic of a disk: V - E + F = 1
  CHECK(static_cast<long>(mesh.z.size()) - static_cast<long>(edge_count.size()) + mesh.F.rows() == 1);
  // the sharpest cage corner bounds what the mesher can achieve; elsewhere >= ~20.7 degrees
  double corner = 180;
  for (long j = 0; j < n; ++j) {
    const cd a = cage.z[j], b = cage.z[(j + 1) % n], p = cage.z[(j + n - 1) % n];
    double ang = std::arg((p - a) / (b - a)) * 180 / kPi;
    if (ang <= 0) ang += 360;
    corner = std::min(corner, ang);
  }
  INFO("min angle " << min_angle << ", sharpest cage corner " << corner);
  CHECK(min_angle >= std::min(20.0, corner / 2.5));
}
}  // namespace

TEST_CASE("triangulate_cage meshes concave cages conformingly with bounded edge length") {
  for (const auto& [pts, h] : {std::pair{test::giraffe_points(), 8.0}, std::pair{test::concave_points(), 10.0},
                               std::pair{serpentine_points(), 6.0}}) {
    const Cage cage = make_cage(pts, "");
    const PlanarMesh mesh = triangulate_cage(cage, h);
    check_mesh(cage, mesh, h);
    // roughly uniform density set by h: edge lengths cluster just below the bound
    std::vector<double> len;
    for (long f = 0; f < mesh.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) len.push_back(std::abs(mesh.z[mesh.F(f, k)] - mesh.z[mesh.F(f, (k + 1) % 3)]));
    std::sort(len.begin(), len.end());
    const double p10 = len[len.size() / 10], p50 = len[len.size() / 2], p90 = len[len.size() * 9 / 10];
    INFO("edge length percentiles 10/50/90: " << p10 << " " << p50 << " " << p90 << " for h " << h);
    CHECK(p50 > 0.45 * h);
    CHECK(p90 / p10 < 3.0);
    // its vertices are all valid Cauchy-Green points (inside or on the cage)
    CHECK(cauchy_green(cage, mesh.z).allFinite());
  }
}

TEST_CASE("triangulate_cage is deterministic") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const PlanarMesh a = triangulate_cage(cage, 9), b = triangulate_cage(cage, 9);
  CHECK(a.z == b.z);
  CHECK(a.F == b.F);
}

TEST_CASE("map_points equals the plain product for any thread count; float costs little accuracy") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const PlanarMesh mesh = triangulate_cage(cage, 4);
  const Eigen::MatrixXcd K = cauchy_green(cage, mesh.z) * szego_matrix(cage);
  Eigen::VectorXcd f = cage.z;
  for (long j = 0; j < f.size(); ++j) f[j] += cd(15 * std::sin(0.4 * j), 10 * std::cos(0.9 * j));
  const Eigen::VectorXcd g = map_points(K, f);
  const Eigen::VectorXcd ref = K * f;
  CHECK((g - ref).cwiseAbs().maxCoeff() < 1e-12 * ref.cwiseAbs().maxCoeff());
  set_thread_count(1);
  const Eigen::VectorXcd g1 = map_points(K, f);
  set_thread_count(0);
  CHECK((g1 - g).cwiseAbs().maxCoeff() == 0);
  // single precision: about 7 digits of the ~400 px coordinates
  const Eigen::VectorXcf gf = map_points(Eigen::MatrixXcf(K.cast<std::complex<float>>()), Eigen::VectorXcf(f.cast<std::complex<float>>()));
  const double err = (gf.cast<cd>() - g).cwiseAbs().maxCoeff();
  WARN("float mapping: " << mesh.z.size() << " points, max error " << err << " px");
  CHECK(err < 0.01);
}

TEST_CASE("quality figures: a similarity target has zero fit error and constant |g'|") {
  const Cage cage = make_cage(test::concave_points(), "");
  const PlanarMesh mesh = triangulate_cage(cage, 10);
  const Eigen::VectorXi keep = points_off_vertices(cage, mesh.z);
  CHECK(keep.size() == mesh.z.size() - cage.z.size());
  Eigen::VectorXcd pts(keep.size());
  for (long i = 0; i < keep.size(); ++i) pts[i] = mesh.z[keep[i]];
  const Eigen::MatrixXcd D1 = cauchy_green_d1(cage, pts);
  const cd a = 2.5 * std::exp(cd(0, 0.4));
  const Eigen::VectorXcd f = (a * cage.z.array() + cd(9, 9)).matrix();
  const DerivativeRange r = derivative_range(D1, f);
  CHECK(r.min == Approx(2.5).epsilon(1e-9));
  CHECK(r.max == Approx(2.5).epsilon(1e-9));
  const FitError e = fit_error(make_boundary_fit(cage), f, f);
  CHECK(e.max < 1e-9);
}

TEST_CASE("conformal_distortion is the largest dilatation over the points, infinite where orientation reverses") {
  // K = (|f_z| + |f_zbar|) / (|f_z| - |f_zbar|) at each point: 4z + i zbar stretches by 5 and 3
  // (K = 5/3; the phase of f_zbar turns the stretch axis only), 2z + zbar by 3 and 1 (K = 3), and
  // a rotation-scaling 3 e^{0.7i} z not at all (K = 1); the figure is their maximum.
  Eigen::VectorXcd fz(3), fzb(3);
  fz << cd(4, 0), cd(2, 0), 3.0 * std::exp(cd(0, 0.7));
  fzb << cd(0, 1), cd(1, 0), cd(0, 0);
  CHECK(conformal_distortion(fz, fzb) == Approx(3.0));
  CHECK(conformal_distortion(fz.head(1), fzb.head(1)) == Approx(5.0 / 3.0));
  CHECK(conformal_distortion(fz.segment(1, 1), fzb.segment(1, 1)) == Approx(3.0));
  CHECK(conformal_distortion(fz.tail(1), fzb.tail(1)) == Approx(1.0));
  // f_zbar = 2 f_z at the third point reverses orientation there (det J = |f_z|^2 - |f_zbar|^2 < 0):
  // a fold, whatever the other points
  fzb[2] = 2.0 * fz[2];
  CHECK(std::isinf(conformal_distortion(fz, fzb)));
}

TEST_CASE("coordinate_field samples one coordinate on a grid with an inside mask") {
  const Cage cage = make_cage(test::concave_points(), "");
  const Eigen::MatrixXcd M = szego_matrix(cage);
  const cd origin(0, -20);
  const CoordinateField f = coordinate_field(cage, M, 3, origin, 5.0, 40, 40);
  REQUIRE(f.value.size() == 1600);
  REQUIRE(f.valid.size() == 1600);
  long inside = 0;
  for (long i = 0; i < 1600; ++i) {
    const cd p = origin + 5.0 * cd(static_cast<double>(i % 40), static_cast<double>(i / 40));
    if (!f.valid[i]) {
      CHECK(f.value[i] == cd(0, 0));
      continue;
    }
    ++inside;
    Eigen::VectorXcd one(1);
    one[0] = p;
    CHECK(std::abs(f.value[i] - (cauchy_green(cage, one) * M.col(3))(0)) < 1e-14);
  }
  CHECK(inside > 200);
  CHECK(inside < 1600);
  const CoordinateField cg = coordinate_field(cage, Eigen::MatrixXcd(), 0, origin, 5.0, 40, 40);
  CHECK(cg.valid.count() == inside);
  CHECK_THROWS(coordinate_field(cage, M, 10, origin, 5.0, 4, 4));
}

TEST_CASE("frame_quality reports fit, |g'| range and scale ratio of a Szegő frame") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const PlanarMesh mesh = triangulate_cage(cage, 6);
  const QualityContext ctx = make_quality_context(cage, mesh.z, 500);
  CHECK(ctx.D1.rows() <= 500);
  CHECK(ctx.D1.rows() > 250);
  const Eigen::VectorXcd sim = (cd(0, 1.5) * cage.z.array() + cd(4, 4)).matrix();
  const FrameQuality q = frame_quality(ctx, sim, szego_matrix(cage) * sim);
  CHECK(q.fit.max < 1e-9);
  CHECK(q.dg.min == Approx(1.5).epsilon(1e-8));
  CHECK(q.scale_ratio == Approx(1.0).epsilon(1e-8));
  Eigen::VectorXcd f = cage.z;
  f[16] += cd(40, 0);  // drag the head
  const FrameQuality b = frame_quality(ctx, f, szego_matrix(cage) * f);
  CHECK(b.fit.max > 1.0);
  CHECK(b.scale_ratio > 1.01);
}

TEST_CASE("Cauchy-Green coordinates do not depend on the thread count") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::VectorXcd z = test::points_inside(cage, 3000);
  const Eigen::MatrixXcd a = cauchy_green(cage, z);
  set_thread_count(1);
  const Eigen::MatrixXcd b = cauchy_green(cage, z);
  set_thread_count(0);
  CHECK((a - b).cwiseAbs().maxCoeff() == 0);
}
