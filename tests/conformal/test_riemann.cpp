#include <catch2/catch.hpp>
#include <cstdio>

#include "conformal/riemann_map.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"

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
  for (int pieces : {25, 50, 100, 200}) {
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
  // G'(0) = exp(u(0)) (the normalisation makes it real positive)
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = 200;
  opt.samples = 16;
  const RiemannSolution sol = solve_riemann(cage, cd(0, 0), opt);
  Eigen::VectorXcd h(2);
  h << cd(1e-4, 0), cd(-1e-4, 0);
  const Eigen::VectorXcd fh = riemann_points(sol, h);
  const cd d = (fh[0] - fh[1]) / 2e-4;
  CHECK(std::abs(d - 0.92703733865068595922) < 1e-7);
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
