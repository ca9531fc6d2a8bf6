#include <catch2/catch.hpp>
#include <cstdio>
#include <limits>

#include "conformal/angle_prescription.hpp"
#include "conformal/boundary_quadrature.hpp"
#include "conformal/conformal_map.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/map_points.hpp"

using namespace deform;
using namespace deform::test;

namespace {

Eigen::VectorXi all_vertices(const Cage& cage) {
  Eigen::VectorXi s(cage.z.size());
  for (long i = 0; i < s.size(); ++i) s[i] = static_cast<int>(i);
  return s;
}

/// Points on every edge, strictly inside, `per_edge` evenly spread (fractions in [margin, 1 - margin]).
Eigen::VectorXcd edge_points(const Cage& cage, int per_edge, double margin) {
  const long n = cage.z.size();
  Eigen::VectorXcd p(n * per_edge);
  for (long e = 0; e < n; ++e)
    for (int q = 0; q < per_edge; ++q) {
      const double t = margin + (1 - 2 * margin) * q / (per_edge - 1.0);
      p[e * per_edge + q] = cage.z[e] + t * (cage.z[(e + 1) % n] - cage.z[e]);
    }
  return p;
}

RefineOptions graded(int pieces, int levels) {
  RefineOptions o;
  o.mode = RefineOptions::Mode::graded;
  o.pieces = pieces;
  o.levels = levels;
  return o;
}

}  // namespace

TEST_CASE("a target cage with the source's own angles gives a similarity") {
  const Cage cage = concave();
  const Eigen::VectorXcd pts = points_inside(cage, 60, 0.02, 3);
  const ConformalPrecompute pre = build_conformal(cage, all_vertices(cage), graded(40, 6), pts);
  SECTION("a similar target cage is reproduced exactly") {
    const cd a = std::polar(1.7, 2.4), b(3, -5);
    const Eigen::VectorXcd target = (a * cage.z.array() + b).matrix();
    const Eigen::VectorXd theta = theta_from_target_cage(cage, all_vertices(cage), target, Eigen::VectorXd());
    Placement pl;
    pl.mode = Placement::Mode::fit_cage;
    pl.cage = target;
    const Eigen::VectorXcd c = conformal_coefficients(pre, theta, pl);
    const Eigen::VectorXcd f = map_points(pre.coords, c);
    CHECK((f - (a * pts.array() + b).matrix()).cwiseAbs().maxCoeff() < 1e-9);
  }
  SECTION("three full turns of every edge are the same similarity (theta unwrapped by 6 pi)") {
    Eigen::VectorXd theta = Eigen::VectorXd::Constant(2 * cage.z.size(), 0.4 + 6 * kPi);
    Placement pl;
    pl.mode = Placement::Mode::fit_cage;
    pl.cage = cage.z;
    const Eigen::VectorXcd f = map_points(pre.coords, conformal_coefficients(pre, theta, pl));
    // a rotation by 0.4 about some centre: |f(z1) - f(z2)| = |z1 - z2| up to the fitted scale
    const cd r = (f[1] - f[0]) / (pts[1] - pts[0]);
    CHECK(std::abs(std::arg(r) - 0.4) < 1e-9);
    const Eigen::VectorXcd g = r * (pts.array() - pts[0]).matrix();
    CHECK((f.array() - f[0] - g.array()).abs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("a polygon target gives straight image edges with the prescribed directions and |f'| > 0") {
  // square -> a quadrilateral with other angles (a kite-like shape), all vertices singular
  const Cage cage = square();
  Eigen::VectorXcd target(4);
  target << cd(-1, -0.5), cd(1.5, -1), cd(1.2, 1.4), cd(-1.3, 0.8);
  const Eigen::VectorXcd pts = points_inside(cage, 200, 1e-3, 3);
  const Eigen::VectorXcd bnd = edge_points(cage, 41, 0.01);
  Eigen::VectorXcd all(pts.size() + bnd.size());
  all << pts, bnd;
  const ConformalPrecompute pre = build_conformal(cage, all_vertices(cage), graded(40, 10), all, cd(0.1, 0.2));
  const Eigen::VectorXd theta = theta_from_target_cage(cage, all_vertices(cage), target, Eigen::VectorXd());
  Placement pl;
  pl.mode = Placement::Mode::fit_cage;
  pl.cage = target;
  const Eigen::VectorXcd c = conformal_coefficients(pre, theta, pl);
  const Eigen::VectorXcd f = map_points(pre.coords, c);
  const Eigen::VectorXcd fb = f.tail(bnd.size());
  // the thesis's derivative fit (4.7) beside the default boundary integral, same refinement
  const ConformalPrecompute pre47 = build_conformal(cage, all_vertices(cage), graded(40, 10), bnd, cd(0.1, 0.2),
                                                    AntiderivativeMethod::derivative_fit);
  const Eigen::VectorXcd fb47 = map_points(pre47.coords, conformal_coefficients(pre47, theta, pl));
  double worst = 0;
  for (int e = 0; e < 4; ++e) {
    const cd dir = (target[(e + 1) % 4] - target[e]) / std::abs(target[(e + 1) % 4] - target[e]);
    double dev = 0, dev47 = 0;
    for (int q = 0; q + 1 < 41; ++q) {
      const cd d = fb[e * 41 + q + 1] - fb[e * 41 + q], d47 = fb47[e * 41 + q + 1] - fb47[e * 41 + q];
      dev = std::max(dev, std::abs(std::arg(d / dir)) * 180 / kPi);
      dev47 = std::max(dev47, std::abs(std::arg(d47 / dir)) * 180 / kPi);
    }
    std::printf("square -> quadrilateral, edge %d: max direction deviation %.3g degrees (derivative fit 4.7: %.3g)\n",
                e, dev, dev47);
    worst = std::max(worst, dev);
  }
  CHECK(worst < 0.01);  // measured 0.007 at s = 244 (0.0015 at s = 324 with 80 pieces)
  const Eigen::VectorXd mod = derivative_modulus(generalized_cauchy_d1(pre.refined, all), c);
  CHECK(mod.minCoeff() > 0);
  std::printf("square -> quadrilateral: s = %d, residual %.3g, min |f'| = %.3g\n", pre.report.s, pre.report.residual,
              mod.minCoeff());
}

TEST_CASE("rotational handles: every frame between keys is conformal and several full turns interpolate") {
  const Cage cage = square();
  const Eigen::VectorXcd pts = points_inside(cage, 150, 1e-3, 3);
  SECTION("rotating every handle by three turns passes through every intermediate rotation") {
    const Eigen::VectorXi singular = all_vertices(cage);
    const ConformalPrecompute pre = build_conformal(cage, singular, graded(16, 4), pts, cd(0, 0));
    std::vector<RotationalHandle> h;
    for (int v = 0; v < 4; ++v) h.push_back({v, 3 * 2 * kPi, 0});
    const Eigen::VectorXd key1 = theta_from_handles(cage, pre.refined.singular, h);
    REQUIRE(key1[0] == Approx(6 * kPi));  // unwrapped, never reduced modulo 2 pi
    Placement pl;
    for (int frame = 0; frame <= 12; ++frame) {
      const double mu = frame / 12.0;
      const Eigen::VectorXcd f = map_points(pre.coords, conformal_coefficients(pre, mu * key1, pl));
      const Eigen::VectorXcd rotated = (std::polar(1.0, 6 * kPi * mu) * pts.array()).matrix();
      CHECK((f - rotated).cwiseAbs().maxCoeff() < 1e-9);
    }
  }
  SECTION("three turns of one handle: theta is followed unwrapped and |f'| > 0 in every frame") {
    const Eigen::VectorXi singular = (Eigen::VectorXi(2) << 0, 2).finished();
    const ConformalPrecompute pre = build_conformal(cage, singular, graded(64, 8), pts, cd(0, 0));
    const Eigen::VectorXd key1 =
        theta_from_handles(cage, pre.refined.singular, {{0, 3 * 2 * kPi, 0}, {2, 0, kPi / 4}});
    const Eigen::MatrixXcd D = generalized_cauchy_d1(pre.refined, pts);
    const Eigen::MatrixXd S = theta_sampling(pre.refined, pre.samples);
    Placement pl;
    double min_mod = 1e300, theta_err = 0;
    for (int frame = 0; frame <= 12; ++frame) {
      const Eigen::VectorXd theta = (frame / 12.0) * key1;
      // Im Log f' on the boundary = Re H(theta): the prescribed angle itself, up to 6 pi, no wrap
      const Eigen::VectorXd got = (pre.hilbert_at_samples * theta.cast<cd>()).real();
      const Eigen::VectorXd want = S * theta;
      for (long i = 0; i < got.size(); ++i)
        if (pre.samples.weight[i] > 1e-3) theta_err = std::max(theta_err, std::abs(got[i] - want[i]));
      min_mod = std::min(min_mod, derivative_modulus(D, conformal_coefficients(pre, theta, pl)).minCoeff());
    }
    std::printf("three-turn handle: max |Im Log f' - theta| on samples of pieces > 1e-3 long: %.3g rad; min |f'| %.3g\n",
                theta_err, min_mod);
    CHECK(theta_err < 1e-3);
    CHECK(min_mod > 0);
  }
}

TEST_CASE("a finite tension bends a target edge outward into an arc and relaxes its corners") {
  const Cage cage = square();
  const Eigen::VectorXi all = all_vertices(cage);
  const Eigen::VectorXd straight = theta_from_target_cage(cage, all, cage.z, Eigen::VectorXd());
  Eigen::VectorXd tension = Eigen::VectorXd::Constant(4, std::numeric_limits<double>::infinity());
  tension[0] = 0;  // edge 0 (bottom) relaxed
  const Eigen::VectorXd bent = theta_from_target_cage(cage, all, cage.z, tension);
  // beta = (pi/2 + pi/2) / (4 (1 + 0)) = pi/4 at both ends of edge 0, nothing elsewhere
  CHECK(bent[1] == Approx(straight[1] - kPi / 4));  // theta^+ of vertex 0
  CHECK(bent[2] == Approx(straight[2] + kPi / 4));  // theta^- of vertex 1
  CHECK(bent[0] == Approx(straight[0]));
  const Eigen::VectorXcd pts = points_inside(cage, 100, 1e-3, 3);
  Eigen::VectorXcd mid(pts.size() + 1);
  mid << pts, cd(0, -1);
  const ConformalPrecompute pre = build_conformal(cage, all, graded(32, 6), mid, cd(0, 0));
  Placement pl;
  const Eigen::VectorXcd c = conformal_coefficients(pre, bent, pl);
  const Eigen::VectorXcd f = map_points(pre.coords, c);
  const Eigen::VectorXcd f0 = map_points(pre.coords, conformal_coefficients(pre, straight, pl));
  // the bottom edge's midpoint moves outward (down) relative to the straight map's image
  CHECK(f[pts.size()].imag() < f0[pts.size()].imag() - 0.05);
  CHECK(derivative_modulus(generalized_cauchy_d1(pre.refined, pts), c).minCoeff() > 0);
}

TEST_CASE("bad conformal inputs are refused with clear errors") {
  const Cage cage = square();
  const Eigen::VectorXcd pts = points_inside(cage, 10, 0.1, 3);
  CHECK_THROWS_AS(build_conformal(cage, (Eigen::VectorXi(2) << 0, 4).finished(), graded(8, 2), pts), InternalError);
  CHECK_THROWS_AS(build_conformal(cage, (Eigen::VectorXi(2) << 1, 1).finished(), graded(8, 2), pts), InternalError);
  CHECK_THROWS_AS(build_conformal(cage, (Eigen::VectorXi(1) << 1).finished(), graded(8, 2), pts, cd(3, 0)), InternalError);
  const ConformalPrecompute pre = build_conformal(cage, (Eigen::VectorXi(2) << 0, 1).finished(), graded(8, 2), pts,
                                                  cd(0, 0));
  Placement pl;
  CHECK_THROWS_AS(conformal_coefficients(pre, Eigen::VectorXd::Zero(3), pl), InternalError);
  CHECK_THROWS_AS(theta_from_handles(cage, pre.refined.singular, {{2, 1, 0}}), InputError);
  CHECK_THROWS_AS(theta_from_target_cage(cage, pre.refined.singular, Eigen::VectorXcd::Zero(3), Eigen::VectorXd()),
                  InputError);
}
