// The Riemann map's inverse, its normalisation at a boundary point, the map of one shape onto another
// through the disk, and the direct eq. 4.9 variant (issue 19), against closed forms and properties.
#include <catch2/catch.hpp>
#include <cstdio>

#include "conformal/riemann_inverse.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using namespace deform::test;

namespace {

RiemannSolution uniform_riemann(const Cage& cage, cd centre, int pieces, int samples = 16) {
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = pieces;
  opt.samples = samples;
  return solve_riemann(cage, centre, opt);
}

/// Points of the disk |w| <= radius on a sunflower spiral.
Eigen::VectorXcd disk_points(int m, double radius) {
  Eigen::VectorXcd w(m);
  for (int i = 0; i < m; ++i) w[i] = std::polar(radius * std::sqrt((i + 0.5) / m), i * 2.399963229728653);
  return w;
}

/// The complete elliptic integral K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
double elliptic_k(double k) {
  double a = 1, b = std::sqrt(1 - k * k);
  for (int i = 0; i < 40; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return kPi / (2 * a);
}

cd cross_ratio(cd a, cd b, cd c, cd d) { return (a - c) * (b - d) / ((b - c) * (a - d)); }

}  // namespace

TEST_CASE("the inverse Riemann map inverts the forward map on a concave cage and on the square") {
  for (int which = 0; which < 2; ++which) {
    const Cage cage = which == 0 ? concave() : square();
    const cd centre = which == 0 ? cd(1.5, 1.2) : cd(0.1, -0.2);
    const RiemannSolution sol = uniform_riemann(cage, centre, 120, 12);
    const RiemannInverseTable table = riemann_inverse_table(sol, cage_scale(cage) / 15);
    // inverse(forward(z)) = z inside
    const Eigen::VectorXcd z = points_inside(cage, 200, 0.01, 3);
    const Eigen::VectorXcd back = riemann_inverse(sol, table, riemann_points(sol, z));
    const double e1 = (back - z).cwiseAbs().maxCoeff();
    // forward(inverse(w)) = w over the disk, and on the circle
    Eigen::VectorXcd w = disk_points(300, 0.999);
    const Eigen::VectorXcd there = riemann_points(sol, riemann_inverse(sol, table, w));
    const double e2 = (there - w).cwiseAbs().maxCoeff();
    Eigen::VectorXcd circle(64);
    for (int i = 0; i < 64; ++i) circle[i] = std::polar(1.0, 0.1 + 2 * kPi * i / 64);
    const Eigen::VectorXcd zb = riemann_inverse(sol, table, circle);
    double on = 0;
    for (long i = 0; i < zb.size(); ++i) on = std::max(on, boundary_distance(cage, zb[i]));
    const double e3 = (riemann_points(sol, zb) - circle).cwiseAbs().maxCoeff();
    std::printf("Riemann inverse (%s): |inv(f(z)) - z| %.3g, |f(inv(w)) - w| %.3g, circle %.3g (off the boundary %.3g)\n",
                which == 0 ? "concave" : "square", e1, e2, e3, on);
    CHECK(e1 < 1e-10);
    CHECK(e2 < 1e-12);
    CHECK(e3 < 1e-10);
    CHECK(on < 1e-12 * cage_scale(cage));
  }
  // a point outside the disk is refused
  const RiemannSolution sol = uniform_riemann(square(), 0, 40, 8);
  const RiemannInverseTable table = riemann_inverse_table(sol, 0.2);
  Eigen::VectorXcd out(1);
  out << cd(0.9, 0.9);
  CHECK_THROWS_AS(riemann_inverse(sol, table, out), InputError);
}

// Normalised at (0, 1), the square's map is f(z) = -i G(z) (G(i) = i by symmetry), so its inverse is
// G^-1(i w), up to the normalisation's angle error (the log derivative's boundary anchors: 3e-8 at 200
// pieces). Square -> disk -> square with B solved on another refinement (so that the identity tests
// both maps, not one): to 1e-8 with the default normalisation (f(0) = 0, f'(0) > 0; interior points
// at least 0.1 inside, where the blend is eq. 4.9's 5e-12; within 0.1 of the boundary the blend is the
// log derivative's, 4e-8 at 200 pieces, test_riemann.cpp), and normalised at a common boundary point
// to the two normalisations' angle errors.
TEST_CASE("the square's inverse Riemann map matches the closed form, and square -> disk -> square is the identity") {
  const Cage cage = square();
  RiemannSolution a = uniform_riemann(cage, 0, 200);
  RiemannSolution b = uniform_riemann(cage, 0, 160);
  const RiemannInverseTable ta = riemann_inverse_table(a, 0.1), tb = riemann_inverse_table(b, 0.1);
  const Eigen::VectorXcd w = disk_points(200, 0.7);
  const double closed = (riemann_inverse(a, ta, w) - w.unaryExpr(&square_inverse)).cwiseAbs().maxCoeff();
  const Eigen::VectorXcd z = points_inside(cage, 300, 0.1, 3), zn = points_inside(cage, 300, 0.01, 3);
  const double identity = (riemann_inverse(b, tb, riemann_points(a, z)) - z).cwiseAbs().maxCoeff();
  const double near = (riemann_inverse(b, tb, riemann_points(a, zn)) - zn).cwiseAbs().maxCoeff();
  // normalised at (0, 1): a quarter turn for f, none for the composition
  const RiemannSolution a0 = a;
  normalise_riemann(a, cd(0, 1));
  normalise_riemann(b, cd(0, 1));
  const RiemannInverseTable tan = riemann_inverse_table(a, 0.1), tbn = riemann_inverse_table(b, 0.1);
  double closed_n = 0;
  const Eigen::VectorXcd za = riemann_inverse(a, tan, w);
  for (long i = 0; i < w.size(); ++i) closed_n = std::max(closed_n, std::abs(za[i] - square_inverse(cd(0, 1) * w[i])));
  const double identity_n = (riemann_inverse(b, tbn, riemann_points(a, z)) - z).cwiseAbs().maxCoeff();
  std::printf("square inverse against the closed form %.3g (normalised at i: %.3g); square -> disk -> square identity "
              "%.3g (to 0.01 of the boundary %.3g; normalised at i: %.3g)\n", closed, closed_n, identity, near, identity_n);
  CHECK(closed < 1e-10);
  CHECK(identity < 1e-8);
  CHECK(near < 1e-7);
  CHECK(closed_n < 1e-7);
  CHECK(identity_n < 2e-7);
  // a's normalised inverse after the unnormalised forward: the quarter turn of the square
  const Eigen::VectorXcd turned = riemann_inverse(a, tan, riemann_points(a0, z));
  CHECK((turned - cd(0, 1) * z).cwiseAbs().maxCoeff() < 1e-7);
  CHECK((turned - z).cwiseAbs().maxCoeff() > 0.1);
}

TEST_CASE("normalise sends the boundary point to 1 and keeps |f|") {
  const Cage cage = concave();
  RiemannSolution sol = uniform_riemann(cage, cd(1.5, 1.2), 100, 8);
  const Eigen::VectorXcd z = points_inside(cage, 100, 0.01, 3);
  const long n = cage.z.size();
  Eigen::VectorXcd b(3 * n);
  for (long j = 0; j < n; ++j)
    for (int q = 0; q < 3; ++q) b[3 * j + q] = cage.z[j] + (0.2 + 0.3 * q) * (cage.z[(j + 1) % n] - cage.z[j]);
  const Eigen::VectorXcd before_in = riemann_points(sol, z), before_b = riemann_points(sol, b);
  const cd point = cage.z[2] + 0.37 * (cage.z[3] - cage.z[2]);
  Eigen::VectorXcd pp(1);
  pp << point;
  normalise_riemann(sol, point);
  const cd fb = riemann_points(sol, pp)[0];
  std::printf("normalise: f(b) = %.17g %+.17gi\n", fb.real(), fb.imag());
  CHECK(std::abs(fb - 1.0) < 1e-14);
  CHECK(std::abs(std::abs(fb) - 1.0) < 1e-14);
  const cd turn = riemann_points(sol, z.head(1))[0] / before_in[0];
  CHECK(std::abs(std::abs(turn) - 1) < 1e-13);
  const Eigen::VectorXcd after_in = riemann_points(sol, z), after_b = riemann_points(sol, b);
  CHECK((after_b.cwiseAbs() - before_b.cwiseAbs()).cwiseAbs().maxCoeff() < 1e-14);
  // inside, the same rotation of the disk (the blend's two evaluations both turned)
  CHECK((after_in - turn * before_in).cwiseAbs().maxCoeff() < 1e-13);
  CHECK(std::abs(riemann_points(sol, Eigen::VectorXcd::Constant(1, cd(1.5, 1.2)))[0]) < 1e-12);
}

// A rectangle of width a and height 1 is the image of the upper half-plane under the Schwarz-Christoffel
// map int dt / sqrt((1 - t^2)(1 - k^2 t^2)), its corners at -1/k, -1, 1, 1/k, where 2 K(k) / K(k') = a
// (K by the AGM). Cross-ratios survive every Moebius map, so the disk images of the corners have the
// half-plane's (k + 1)^2 / (4 k): the conformal modulus.
TEST_CASE("the Riemann map of a rectangle gives its conformal modulus (cross-ratio of the corners' images)") {
  for (double aspect : {2.0, 3.0}) {
    double lo = 1e-6, hi = 1 - 1e-12;  // 2 K(k) / K(k') grows with k
    for (int i = 0; i < 200; ++i) {
      const double k = 0.5 * (lo + hi);
      (2 * elliptic_k(k) / elliptic_k(std::sqrt(1 - k * k)) < aspect ? lo : hi) = k;
    }
    const double k = 0.5 * (lo + hi), expected = (k + 1) * (k + 1) / (4 * k);
    Eigen::VectorXcd z(4);
    z << cd(0, 0), cd(aspect, 0), cd(aspect, 1), cd(0, 1);
    const Cage cage = make_cage(z, "rectangle");
    const RiemannSolution sol = uniform_riemann(cage, cd(aspect / 2, 0.5), 160);
    const Eigen::VectorXcd f = riemann_points(sol, cage.z);
    // x1 = -1/k -> vertex 3, x2 = -1 -> vertex 0, x3 = 1 -> vertex 1, x4 = 1/k -> vertex 2
    const cd got = cross_ratio(f[3], f[0], f[1], f[2]);
    std::printf("rectangle %g x 1: cross-ratio %.12g %+.2gi, expected %.12g (k = %.12g), boundary_modulus_error %.3g\n",
                aspect, got.real(), got.imag(), expected, k, sol.boundary_modulus_error);
    CHECK(std::abs(got - expected) < 1e-6 * expected);
  }
}

// riemann_formula "direct-eq4.9": where the map does not crowd it is the blend (the square: the blend
// is eq. 4.9 there, and both match the closed form); where it crowds (the 5 x 1 strip's far end,
// |f'| ~ 1e-6) its g has an absolute error of ~1e-5 and the direct value departs from the fold-free
// log derivative's by far more than the blend does (which is the log derivative there).
TEST_CASE("the direct eq. 4.9 variant is the blend on the square and departs from it where the map crowds") {
  RiemannSolution sq = uniform_riemann(square(), 0, 200);
  const Eigen::VectorXcd z = points_inside(square(), 40, 0.05, 3);
  const Eigen::VectorXcd blend = riemann_points(sq, z);
  sq.formula = RiemannFormula::direct;
  const Eigen::VectorXcd direct = riemann_points(sq, z);
  double err = 0;
  for (long i = 0; i < z.size(); ++i) err = std::max(err, std::abs(square_inverse(direct[i]) - z[i]));
  CHECK(err < 1e-10);
  CHECK((direct - blend).cwiseAbs().maxCoeff() < 1e-15);

  Eigen::VectorXcd s(4);
  s << cd(0, 0), cd(5, 0), cd(5, 1), cd(0, 1);
  RiemannSolution strip = uniform_riemann(make_cage(s, "strip"), cd(0.5, 0.5), 48, 8);
  Eigen::VectorXcd far(2);
  far << cd(4.5, 0.5), cd(4.8, 0.3);
  const Eigen::VectorXcd b = riemann_points(strip, far);
  strip.formula = RiemannFormula::log_derivative;
  const Eigen::VectorXcd l = riemann_points(strip, far);
  strip.formula = RiemannFormula::direct;
  const Eigen::VectorXcd d = riemann_points(strip, far);
  const Eigen::VectorXd fp = riemann_derivative_modulus(strip, far);
  std::printf("strip far end: |direct - log f'| / |f'| = %.3g %.3g, |blend - log f'| = %.3g\n",
              std::abs(d[0] - l[0]) / fp[0], std::abs(d[1] - l[1]) / fp[1], (b - l).cwiseAbs().maxCoeff());
  CHECK((b - l).cwiseAbs().maxCoeff() == 0.0);
  // off by more than a fifth of the image of a unit step there (the blend's own bound: 5%)
  CHECK(std::abs(d[0] - l[0]) > 0.2 * fp[0]);
  CHECK(std::abs(d[1] - l[1]) > 0.2 * fp[1]);
}
