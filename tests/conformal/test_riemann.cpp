#include <catch2/catch.hpp>
#include <cstdio>

#include "conformal/riemann_map.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using namespace deform::test;

namespace {

/// Exact inverse of the Riemann map of [-1,1]^2 (DESIGN.md section 8):
/// G^{-1}(w) = e^{i pi/4} F(e^{-i pi/4} w) 2 sqrt(2) / varpi, F(w) = w 2F1(1/4, 1/2; 5/4; w^4), by its
/// power series (|w| <= 0.95 here, so w^4 <= 0.82 and 400 terms reach rounding).
cd square_inverse(cd w) {
  const cd rot = std::polar(1.0, kPi / 4);
  const cd x = w / rot, x4 = x * x * x * x;
  cd term = 1, sum = 1;
  for (int n = 0; n < 400; ++n) {
    term *= (0.25 + n) * (0.5 + n) / ((1.25 + n) * (n + 1.0)) * x4;
    sum += term;
  }
  const double varpi = 2.6220575542921198;
  return rot * x * sum * (2 * std::sqrt(2.0) / varpi);
}

}  // namespace

TEST_CASE("Riemann map of the square matches the exact map to 1e-8 inside (convergence printed)") {
  const Cage cage = square();
  const Eigen::VectorXcd pts = inside_points(cage, 40, 0.05);
  Eigen::VectorXcd special(2);
  special << cd(0, 0), cd(0.5, 0);
  double last = 1;
  // f comes from its log derivative (riemann_map.hpp), which on this smooth, uncrowded map is far
  // less accurate than eq. 4.9 evaluated directly (at 100 / 200 pieces 2.6e-7 / 3.6e-8 against
  // 2.6e-9 / 5.2e-12): its boundary anchors carry the fits' boundary error (the interior of eq. 4.9
  // does not: the fit's error oscillates piece by piece and decays inward). 1e-8 at 340 pieces.
  for (int pieces : {25, 50, 100, 200, 340}) {
    RefineOptions opt;
    opt.mode = RefineOptions::Mode::uniform;
    opt.pieces = pieces;
    opt.samples = 16;
    const RiemannSolution sol = solve_riemann(cage, cd(0, 0), opt);
    const Eigen::VectorXcd f = riemann_points(sol, pts);
    double err = 0;
    for (long i = 0; i < pts.size(); ++i) err = std::max(err, std::abs(square_inverse(f[i]) - pts[i]));
    const Eigen::VectorXcd g = riemann_points(sol, special);
    std::printf("Riemann square uniform pieces %d: s = %d, k = %d, residual %.3g, max |G^-1(G(z)) - z| = %.3g, "
                "G(0.5) error %.3g\n",
                pieces, sol.report.s, sol.report.k, sol.report.residual, err,
                std::abs(g[1] - 0.46566654962266198483));
    last = err;
  }
  CHECK(last < 1e-8);
  // G'(0) = 0.92703733865068595922 (DESIGN.md section 8), from |exp(h(0))|: h = log f' is what the map is
  // computed from
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = 200;
  opt.samples = 16;
  const RiemannSolution sol = solve_riemann(cage, cd(0, 0), opt);
  Eigen::VectorXcd zero(1);
  zero << cd(0, 0);
  CHECK(std::abs(riemann_derivative_modulus(sol, zero)[0] - 0.92703733865068595922) < 1e-9);
  // and by finite differences of f on one side of the centre (points that take the same anchor:
  // across an anchor switch f jumps by about the fits' error, 1e-9 here; riemann_map.hpp)
  Eigen::VectorXcd h(2);
  h << cd(0.5 + 1e-4, 0), cd(0.5 - 1e-4, 0);
  const Eigen::VectorXcd fh = riemann_points(sol, h);
  Eigen::VectorXcd half(1);
  half << cd(0.5, 0);
  const double d = std::abs((fh[0] - fh[1]) / 2e-4);
  CHECK(std::abs(d - riemann_derivative_modulus(sol, half)[0]) < 1e-6 * d);
}

TEST_CASE("the Riemann map sends the boundary to the unit circle and refuses a centre outside the cage") {
  const Cage cage = concave();
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::graded;
  opt.pieces = 60;
  opt.levels = 8;
  const RiemannSolution sol = solve_riemann(cage, cd(1.5, 1.2), opt);
  const long n = cage.z.size();
  Eigen::VectorXcd b(3 * n);
  for (long j = 0; j < n; ++j)
    for (int q = 0; q < 3; ++q) b[3 * j + q] = cage.z[j] + (0.2 + 0.3 * q) * (cage.z[(j + 1) % n] - cage.z[j]);
  const Eigen::VectorXcd f = riemann_points(sol, b);
  CHECK((f.cwiseAbs().array() - 1.0).abs().maxCoeff() < 1e-4);
  const Eigen::VectorXcd in = riemann_points(sol, inside_points(cage, 50, 0.01));
  CHECK(in.cwiseAbs().maxCoeff() < 1);
  CHECK_THROWS_AS(solve_riemann(cage, cd(5, 5), opt), InputError);
  CHECK_THROWS_AS(solve_riemann(cage, cage.z[2], opt), InputError);
}

// Crowding (the horse's legs): in a strip of width 1 the Riemann map decays like |f'| ~ exp(-pi x)
// away from the centre (the strip's map to a half-strip is exp(pi z); far from both ends the
// corrections are exp(-pi d) of the distance d to an end). On the 5 x 1 rectangle |f'| falls to
// ~1e-6 at the far end (1e-13 at its corners; image edges 3e-8): eq. 4.9 evaluated directly cannot resolve it (g's
// fit has an absolute error of 1e-5), the log derivative gives it to a relative 1e-3, and the
// triangulation's images keep their orientation.
TEST_CASE("the Riemann map of a long rectangle crowds like exp(-pi x) and folds no triangle") {
  Eigen::VectorXcd z(4);
  z << cd(0, 0), cd(5, 0), cd(5, 1), cd(0, 1);
  const Cage cage = make_cage(z, "strip");
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = 48;
  const RiemannSolution sol = solve_riemann(cage, cd(0.5, 0.5), opt);
  Eigen::VectorXcd mid(3);
  mid << cd(2.5, 0.5), cd(3.5, 0.5), cd(4.5, 0.5);
  const Eigen::VectorXd d = riemann_derivative_modulus(sol, mid);
  std::printf("strip: |f'| at x = 2.5, 3.5, 4.5: %.4g %.4g %.4g; ratio %.6f (exp(-pi) = %.6f)\n", d[0], d[1], d[2], d[1] / d[0],
              std::exp(-kPi));
  CHECK(std::abs(d[1] / d[0] / std::exp(-kPi) - 1) < 5e-3);
  const PlanarMesh pm = triangulate_cage(cage, 0.1);
  const Eigen::VectorXcd f = riemann_points(sol, pm.z);
  CHECK((f.cwiseAbs().array() <= 1 + 1e-12).all());
  int folds = 0;
  double smallest = 1e300;
  for (long t = 0; t < pm.F.rows(); ++t) {
    const cd a = f[pm.F(t, 0)], b = f[pm.F(t, 1)], c = f[pm.F(t, 2)];
    const double det = std::imag(std::conj(b - a) * (c - a));
    if (det < 0) ++folds;
    smallest = std::min(smallest, std::abs(b - a));
  }
  std::printf("strip: %ld triangles, %d folds, smallest image edge %.3g\n", static_cast<long>(pm.F.rows()), folds, smallest);
  CHECK(folds == 0);
  CHECK(smallest < 1e-7);  // the test does reach the crowded end
}
