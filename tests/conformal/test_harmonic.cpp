#include <catch2/catch.hpp>
#include <cstdio>

#include "conformal/dirichlet.hpp"
#include "conformal/harmonic_coordinates.hpp"
#include "fixtures.hpp"

using namespace deform;
using namespace deform::test;

TEST_CASE("harmonic coordinates of a rectangle are the bilinear functions") {
  // (1-x)(1-y) and its siblings are harmonic (their Laplacian is 0) and equal the hats on the edges
  Eigen::VectorXcd z(4);
  z << cd(0, 0), cd(2, 0), cd(2, 1), cd(0, 1);
  const Cage cage = make_cage(z, "rect");
  const Eigen::VectorXcd pts = points_inside(cage, 50, 0.0, 3);
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::graded;
  opt.pieces = 24;
  opt.levels = 6;
  const HarmonicPrecompute h = harmonic_coordinates(cage, opt, pts);
  double err = 0;
  for (long i = 0; i < pts.size(); ++i) {
    const double x = pts[i].real() / 2, y = pts[i].imag();
    const double exact[4] = {(1 - x) * (1 - y), x * (1 - y), x * y, (1 - x) * y};
    for (int v = 0; v < 4; ++v) err = std::max(err, std::abs(h.weights(i, v) - exact[v]));
  }
  std::printf("rectangle harmonic coordinates: s = %d, residual %.3g, max error %.3g\n", h.report.s, h.report.residual, err);
  CHECK(err < 1e-7);
}

TEST_CASE("harmonic coordinates of the L-shape: partition of unity, linear precision, Lagrange property, non-negative") {
  const Cage cage = l_shape();
  const long n = cage.z.size();
  Eigen::VectorXcd pts(60 + n);
  pts << points_inside(cage, 60, 1e-3, 3), cage.z;
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::graded;
  opt.pieces = 48;
  opt.levels = 12;
  const HarmonicPrecompute h = harmonic_coordinates(cage, opt, pts);
  CHECK((h.weights.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-10);
  CHECK((h.weights.cast<cd>() * cage.z - pts).cwiseAbs().maxCoeff() < 1e-9);
  // maximum principle: within the boundary residual of [0, 1]; at the vertices (limits between
  // samples) the Lagrange property to the same order
  const Eigen::MatrixXd at_vertices = h.weights.bottomRows(n);
  const double lagrange = (at_vertices - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff();
  std::printf("L-shape harmonic coordinates: s = %d, residual %.3g, min weight %.3g, Lagrange error %.3g\n",
              h.report.s, h.report.residual, h.weights.minCoeff(), lagrange);
  CHECK(h.weights.minCoeff() > -2 * h.report.residual);
  CHECK(lagrange < 2 * h.report.residual);
}

TEST_CASE("automatic refinement meets the requested tolerance and reports what it tried") {
  const Cage cage = l_shape();
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::automatic;
  opt.tolerance = 1e-5;
  const DirichletSolution sol = solve_dirichlet(cage, Eigen::VectorXi(), opt, [](cd w) { return w.real() * w.real(); });
  std::printf("automatic L-shape, tolerance 1e-5: %s %d pieces, %d levels, s = %d, residual %.3g\ntried: %s\n",
              sol.report.mode.c_str(), sol.report.pieces, sol.report.levels, sol.report.s, sol.report.residual,
              sol.report.tried.c_str());
  CHECK(sol.report.met);
  CHECK(sol.report.residual <= 1e-5);
  CHECK(sol.report.mode == "graded");  // uniform refinement cannot reach it within max_functions
  Eigen::VectorXcd p(1);
  p << cd(0.99, 0.99);
  // maximum principle: the interior error is at most the boundary's (range of x^2 on the L is 4)
  CHECK(std::abs(dirichlet_values(sol, p)[0] - 1.0267919261073) <= 4 * sol.report.residual);
  SECTION("a tolerance out of the families' reach stops them early and says why") {
    RefineOptions o = opt;
    o.tolerance = 1e-9;
    const DirichletSolution s3 = solve_dirichlet(cage, Eigen::VectorXi(), o, [](cd w) { return w.real() * w.real(); });
    std::printf("L-shape at 1e-9: %s %d pieces, %d levels, s = %d, residual %.3g\ntried: %s\n", s3.report.mode.c_str(),
                s3.report.pieces, s3.report.levels, s3.report.s, s3.report.residual, s3.report.tried.c_str());
    CHECK_FALSE(s3.report.met);
    CHECK(s3.report.mode == "graded");
    CHECK(s3.report.tried.find("uniform 384 0 s=768 skipped (predicted") != std::string::npos);
  }
  SECTION("an unreachable tolerance returns the best candidate and says it was not met") {
    RefineOptions o = opt;
    o.tolerance = 1e-14;
    o.max_functions = 200;
    const DirichletSolution s2 = solve_dirichlet(cage, Eigen::VectorXi(), o, [](cd w) { return w.real() * w.real(); });
    CHECK_FALSE(s2.report.met);
    CHECK(s2.report.s <= 200);
    std::printf("unreachable within 200: s = %d, residual %.3g\ntried: %s\n", s2.report.s, s2.report.residual, s2.report.tried.c_str());
  }
}

TEST_CASE("automatic refinement of the square's Riemann data chooses uniform pieces") {
  // docs/DESIGN.md section 2: grading stalls on the smooth Riemann map of the square; log|w| is its
  // Dirichlet data (4.10, centre 0)
  const Cage cage = square();
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::automatic;
  opt.tolerance = 1e-8;
  const DirichletSolution sol = solve_dirichlet(cage, Eigen::VectorXi(), opt, [](cd w) { return std::log(std::abs(w)); });
  std::printf("automatic square, tolerance 1e-8: %s %d pieces, %d levels, s = %d, residual %.3g\ntried: %s\n",
              sol.report.mode.c_str(), sol.report.pieces, sol.report.levels, sol.report.s, sol.report.residual,
              sol.report.tried.c_str());
  CHECK(sol.report.mode == "uniform");
  // uniform converges ~8x per doubling here: its family must not be stopped by an early, slower
  // doubling (an extrapolation from the third candidate would stop at 4e-4); 2.3e-7 at 256 pieces
  CHECK(sol.report.residual < 1e-6);
  CHECK_FALSE(sol.report.met);
  // grading stalls: the graded families stop after few candidates
  CHECK(sol.report.tried.find("skipped (8 levels no better than 4") != std::string::npos);
}
