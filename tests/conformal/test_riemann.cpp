#include <catch2/catch.hpp>
#include <cstdio>

#include "conformal/riemann_map.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using namespace deform::test;

TEST_CASE("Riemann map of the square matches the exact map to 1e-10 inside (convergence printed)") {
  const Cage cage = square();
  const Eigen::VectorXcd pts = points_inside(cage, 40, 0.05, 3);
  Eigen::VectorXcd special(2);
  special << cd(0, 0), cd(0.5, 0);
  double last = 1;
  // on this smooth, uncrowded map the blend is eq. 4.9 evaluated directly (w = 1 at these points),
  // whose error decays inward from the boundary: 2.6e-9 / 5.2e-12 at 100 / 200 pieces (the log
  // derivative alone: 2.6e-7 / 3.6e-8, its boundary anchors carry the fits' boundary error)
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
    if (pieces == 200) CHECK(riemann_blend_weight(sol, pts).minCoeff() == 1.0);
  }
  CHECK(last < 1e-10);
  // G'(0) = 0.92703733865068595922 (docs/DESIGN.md section 8), from |exp(h(0))|: h = log f' is what the map is
  // computed from
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = 200;
  opt.samples = 16;
  const RiemannSolution sol = solve_riemann(cage, cd(0, 0), opt);
  Eigen::VectorXcd zero(1);
  zero << cd(0, 0);
  CHECK(std::abs(riemann_derivative_modulus(sol, zero)[0] - 0.92703733865068595922) < 1e-9);
  // and by finite differences of f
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
  const Eigen::VectorXcd in = riemann_points(sol, points_inside(cage, 50, 0.01, 3));
  CHECK(in.cwiseAbs().maxCoeff() < 1);
  // the job's centre is checked by the caller (strictly_inside): here a broken contract
  CHECK_THROWS_AS(solve_riemann(cage, cd(5, 5), opt), InternalError);
  CHECK_THROWS_AS(solve_riemann(cage, cage.z[2], opt), InternalError);
}

namespace {
// The 5 x 1 rectangle (a strip) of the two tests below, its Riemann map centred near one end.
Cage strip_cage() {
  Eigen::VectorXcd z(4);
  z << cd(0, 0), cd(5, 0), cd(5, 1), cd(0, 1);
  return make_cage(z, "strip");
}
RiemannSolution strip_riemann(const Cage& cage) {
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = 48;
  return solve_riemann(cage, cd(0.5, 0.5), opt);
}
}  // namespace

// Crowding (the horse's legs): in a strip of width 1 the Riemann map decays like |f'| ~ exp(-pi x)
// away from the centre (the strip's map to a half-strip is exp(pi z); far from both ends the
// corrections are exp(-pi d) of the distance d to an end). On the 5 x 1 rectangle |f'| falls to
// ~1e-6 at the far end (1e-13 at its corners; image edges 3e-8): eq. 4.9 evaluated directly cannot resolve it (g's
// fit has an absolute error of 1e-5), the log derivative gives it to a relative 1e-3, and the
// triangulation's images keep their orientation.
TEST_CASE("the Riemann map of a long rectangle crowds like exp(-pi x) and folds no triangle") {
  const Cage cage = strip_cage();
  const RiemannSolution sol = strip_riemann(cage);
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

// The blend w f_direct + (1 - w) f_log (riemann_map.hpp) across its transition: on the 5 x 1 strip
// w falls from 1 to 0 along the axis as |f'| decays like exp(-pi x), and toward the long edge as
// the distance to the boundary does. Finite differences of f at a step far below the transition's
// width must match |f'| (from the log derivative) to 5%, the rule's bound on the blend's derivative
// error: an abrupt switch between the two evaluations (they differ by up to ~E, their errors) or a
// blend too steep for the difference would show as a jump of ~E against |f'| * step.
TEST_CASE("the Riemann map's blend of eq. 4.9 and the log derivative is continuous across its transition") {
  const Cage cage = strip_cage();
  const RiemannSolution sol = strip_riemann(cage);
  const double E = std::max(sol.direct_error, sol.boundary_modulus_error);
  const double step = 1e-5;
  struct Line {
    cd from, to;
  };
  for (const Line& line : {Line{cd(0.5, 0.5), cd(4.9, 0.5)}, Line{cd(1.0, 0.5), cd(1.0, 0.0)}}) {
    // where w crosses from 1 to 0 along the line (cheap: no f_log needed for w)
    const int coarse = 441;
    Eigen::VectorXcd c(coarse);
    for (int i = 0; i < coarse; ++i) c[i] = line.from + (line.to - line.from) * (i / (coarse - 1.0));
    const Eigen::VectorXd wc = riemann_blend_weight(sol, c);
    REQUIRE(wc[0] > 0.9);
    REQUIRE(wc[coarse - 1] == 0.0);
    // pairs of points a step apart, at 40 places spread over the transition 0 < w < 1
    std::vector<cd> at;
    for (int i = 0; i < coarse; ++i)
      if (wc[i] > 0 && wc[i] < 1) at.push_back(c[i]);
    REQUIRE(at.size() >= 4);
    const cd dir = (line.to - line.from) / std::abs(line.to - line.from);
    const long np = std::min<long>(40, static_cast<long>(at.size()));
    Eigen::VectorXcd p(2 * np), mid(np);
    for (long q = 0; q < np; ++q) {
      const cd x = at[static_cast<size_t>(q * static_cast<long>(at.size()) / np)];
      p[2 * q] = x - 0.5 * step * dir;
      p[2 * q + 1] = x + 0.5 * step * dir;
      mid[q] = x;
    }
    const Eigen::VectorXcd f = riemann_points(sol, p), fl = riemann_points_log_derivative(sol, p);
    const Eigen::VectorXd d = riemann_derivative_modulus(sol, mid), w = riemann_blend_weight(sol, mid);
    // f_log alone jumps where the two points take different anchors (its seam, riemann_map.hpp):
    // there the blend may only weaken the jump, by its weight (1 - w)
    double worst = 0, gap = 0;
    int seams = 0;
    for (long q = 0; q < np; ++q) {
      const double e = std::abs(std::abs(f[2 * q + 1] - f[2 * q]) / step - d[q]) / d[q];
      const double el = std::abs(std::abs(fl[2 * q + 1] - fl[2 * q]) / step - d[q]) / d[q];
      if (el > 0.05) {
        ++seams;
        CHECK(e <= (1 - w[q]) * el + 0.05);
      } else {
        worst = std::max(worst, e);
      }
      gap = std::max(gap, std::abs(f[2 * q] - fl[2 * q]) / E);
    }
    std::printf("blend from (%g, %g): transition %ld of %d coarse points, w %.3g..%.3g, |f'| %.3g..%.3g, E %.3g, "
                "max relative finite-difference error %.3g (%d pairs across a seam of f_log), max |f - f_log| / E %.3g\n",
                line.from.real(), line.from.imag(), static_cast<long>(at.size()), coarse, w.minCoeff(), w.maxCoeff(),
                d.minCoeff(), d.maxCoeff(), E, worst, seams, gap);
    CHECK(worst < 0.05);
    CHECK(seams < np / 4);
    CHECK(gap < 3);
  }
}
