#include <catch2/catch.hpp>
#include <cstdio>

#include "conformal/dirichlet.hpp"
#include "fixtures.hpp"

using namespace deform;
using namespace deform::test;

TEST_CASE("Dirichlet problem on the L-shape matches the lightning-solver value at 0.99+0.99i with graded refinement") {
  // docs/DESIGN.md section 8 (Trefethen): the harmonic extension of x^2 at 0.99+0.99i is 1.0267919261073
  const Cage cage = l_shape();
  Eigen::VectorXcd p(1);
  p << cd(0.99, 0.99);
  const double exact = 1.0267919261073;
  double uniform_best = 1, graded_best = 1;
  for (int levels : {0, 4, 8, 12}) {
    for (int pieces : {24, 48, 96}) {
      RefineOptions opt;
      opt.mode = levels ? RefineOptions::Mode::graded : RefineOptions::Mode::uniform;
      opt.pieces = pieces;
      opt.levels = levels;
      const DirichletSolution sol = solve_dirichlet(cage, Eigen::VectorXi(), opt, [](cd w) { return w.real() * w.real(); });
      const double err = std::abs(dirichlet_values(sol, p)[0] - exact);
      std::printf("L-shape %s pieces %d levels %d: s = %d, k = %d, residual %.3g, error %.3g\n", sol.report.mode.c_str(),
                  pieces, levels, sol.report.s, sol.report.k, sol.report.residual, err);
      (levels ? graded_best : uniform_best) = std::min(levels ? graded_best : uniform_best, err);
      // maximum principle: the error inside is at most the largest boundary error (x^2 ranges over 4)
      CHECK(err <= 4 * sol.report.residual);
    }
  }
  CHECK(graded_best < 1e-7);     // measured 1.2e-8 at s = 336 (24 pieces, 12 levels)
  CHECK(uniform_best > 1e-4);    // uniform refinement converges slowly at the corners (docs/DESIGN.md section 2)
}
