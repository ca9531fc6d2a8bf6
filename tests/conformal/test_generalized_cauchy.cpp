#include <catch2/catch.hpp>

#include "conformal/generalized_cauchy.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"

using namespace deform;
using namespace deform::test;

namespace {

/// Cauchy integral (eq. 4.2) of the piecewise-quadratic function with basis values c (order 0), or of
/// its derivative kernel 1/(w - z)^2 (order 1), by composite 8-point Gauss-Legendre quadrature with
/// 400 panels per piece: the independent oracle for the closed forms.
cd cauchy_integral(const RefinedCage& rc, const Eigen::VectorXcd& c, cd z, int order) {
  static const double x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                              0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
  static const double w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                              0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const long r = rc.z.size();
  const int panels = 400;
  cd sum = 0;
  for (long j = 0; j < r; ++j) {
    const cd a = rc.z[j], b = rc.z[(j + 1) % r];
    const cd f0 = c[rc.cv_plus[j]], fc = c[rc.ce[j]], f1 = c[rc.cv_minus[(j + 1) % r]];
    for (int p = 0; p < panels; ++p)
      for (int q = 0; q < 8; ++q) {
        const double t = (p + 0.5 + 0.5 * x[q]) / panels;
        const cd f = f0 * ((1 - t) * (1 - 2 * t)) + fc * (4 * t * (1 - t)) + f1 * (t * (2 * t - 1));
        const cd kern = order == 0 ? 1.0 / (a + t * (b - a) - z) : 1.0 / std::pow(a + t * (b - a) - z, 2);
        sum += 0.5 * w[q] / panels * (b - a) * f * kern;
      }
  }
  return sum / cd(0, 2 * kPi);
}

Eigen::VectorXcd random_coefficients(int s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXcd c(s);
  for (int i = 0; i < s; ++i) c[i] = cd(U(rng), U(rng));
  return c;
}

}  // namespace

TEST_CASE("generalized Cauchy coordinates equal the Cauchy integral of a discontinuous piecewise-quadratic function") {
  const Cage cage = concave();
  const Eigen::VectorXi singular = (Eigen::VectorXi(3) << 0, 3, 5).finished();
  const RefinedCage rc = refine_cage(cage, singular, RefineOptions::Mode::graded, 14, 2, 0.35);
  REQUIRE(rc.functions == 2 * rc.z.size() + 3);
  const Eigen::VectorXcd c = random_coefficients(rc.functions, 11);
  const Eigen::VectorXcd pts = points_inside(cage, 25, 0.05, 3);
  const Eigen::VectorXcd g = generalized_cauchy(rc, pts) * c;
  const Eigen::VectorXcd dg = generalized_cauchy_d1(rc, pts) * c;
  double e0 = 0, e1 = 0;
  for (long i = 0; i < pts.size(); ++i) {
    e0 = std::max(e0, std::abs(g[i] - cauchy_integral(rc, c, pts[i], 0)));
    e1 = std::max(e1, std::abs(dg[i] - cauchy_integral(rc, c, pts[i], 1)));
  }
  CHECK(e0 < 1e-10);
  CHECK(e1 < 1e-9);
}

TEST_CASE("generalized Cauchy derivatives match finite differences of the coordinates") {
  const Cage cage = l_shape();
  const RefinedCage rc = refine_cage(cage, (Eigen::VectorXi(2) << 2, 4).finished(), RefineOptions::Mode::graded, 24,
                                     4, 0.35);
  const Eigen::VectorXcd pts = points_inside(cage, 20, 0.05, 3);
  // fourth-order central differences, h = 3e-5: truncation ~h^4 f^(5), rounding ~1e-11
  auto fd = [&](cd h) -> Eigen::MatrixXcd {
    auto K = [&](cd d) -> Eigen::MatrixXcd { return generalized_cauchy(rc, (pts.array() + d).matrix()); };
    return ((K(-2.0 * h) - K(2.0 * h)) + 8.0 * (K(h) - K(-h))) / (12.0 * h);
  };
  const Eigen::MatrixXcd D = generalized_cauchy_d1(rc, pts);
  const Eigen::MatrixXcd fdr = fd(3e-5), fdi = fd(cd(0, 3e-5));
  CHECK((D - fdr).cwiseAbs().maxCoeff() < 1e-7);
  CHECK((D - fdi).cwiseAbs().maxCoeff() < 1e-7);  // holomorphic: the same in both directions
}

TEST_CASE("generalized Cauchy coordinates reproduce constants, linear and quadratic functions, inside and on the boundary") {
  const Cage cage = concave();
  const RefinedCage rc = refine_cage(cage, (Eigen::VectorXi(2) << 1, 4).finished(), RefineOptions::Mode::graded, 20,
                                     3, 0.35);
  // interior points, points on pieces, at virtual and regular vertices, and at the singular vertices
  Eigen::VectorXcd pts(30 + 3 * rc.z.size());
  pts.head(30) = points_inside(cage, 30, 1e-3, 3);
  const long r = rc.z.size();
  for (long j = 0; j < r; ++j) {
    const cd a = rc.z[j], b = rc.z[(j + 1) % r];
    pts[30 + 3 * j] = a;
    pts[31 + 3 * j] = a + 0.3 * (b - a);
    pts[32 + 3 * j] = a + 0.5 * (b - a);
  }
  const Eigen::MatrixXcd K = generalized_cauchy(rc, pts);
  const Eigen::MatrixXcd D = generalized_cauchy_d1(rc, pts);
  REQUIRE(K.allFinite());
  REQUIRE(D.allFinite());
  const auto one = nodal_values(rc, [](cd) { return cd(1); });
  const auto lin = nodal_values(rc, [](cd z) { return z; });
  const auto quad = nodal_values(rc, [](cd z) { return z * z; });
  // away from the singular vertices (where a point is evaluated 1e-8 inside) to rounding
  const double shift = 1e-7 * 5;
  CHECK(((K * one).array() - 1.0).abs().maxCoeff() < 1e-12);
  CHECK((K * lin - pts).cwiseAbs().maxCoeff() < shift);
  CHECK((K * quad - pts.cwiseProduct(pts)).cwiseAbs().maxCoeff() < 10 * shift);
  // derivatives at vertices are evaluated 1e-6 of a piece inside: 1/B terms of ~1e7 cancel there
  CHECK((D * one).cwiseAbs().maxCoeff() < 1e-8);
  CHECK(((D * lin).array() - 1.0).abs().maxCoeff() < 1e-8);
  CHECK((D * quad - 2.0 * pts).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("boundary values are the limits from inside, at virtual and regular vertices too") {
  const Cage cage = l_shape();
  const RefinedCage rc = refine_cage(cage, (Eigen::VectorXi(1) << 2).finished(), RefineOptions::Mode::graded, 16, 3,
                                     0.35);
  const Eigen::VectorXcd c = random_coefficients(rc.functions, 5);
  const long r = rc.z.size();
  double worst = 0;
  for (long j = 0; j < r; ++j) {
    if (rc.is_singular(static_cast<int>(j))) continue;
    const cd a = rc.z[j], b = rc.z[(j + 1) % r], prev = rc.z[(j + r - 1) % r];
    for (double t : {0.0, 0.37}) {
      const cd w = a + t * (b - a);
      // inward direction: the bisector at a vertex, the left normal on a piece
      cd in = (b - a) / std::abs(b - a) * cd(0, 1);
      if (t == 0) {
        const cd u1 = (b - a) / std::abs(b - a), u0 = (prev - a) / std::abs(prev - a);
        double alpha = std::arg(u0 / u1);
        if (alpha <= 0) alpha += 2 * kPi;
        in = u1 * std::polar(1.0, alpha / 2);
      }
      Eigen::VectorXcd two(2);
      two << w, w + 1e-11 * in;
      const Eigen::VectorXcd g = generalized_cauchy(rc, two) * c;
      worst = std::max(worst, std::abs(g[0] - g[1]));
    }
  }
  CHECK(worst < 1e-7);
}

TEST_CASE("a point at a singular vertex is evaluated just inside, never NaN; outside points are refused") {
  const Cage cage = square();
  const RefinedCage rc = refine_cage(cage, (Eigen::VectorXi(4) << 0, 1, 2, 3).finished(), RefineOptions::Mode::uniform,
                                     8, 0, 0.35);
  Eigen::VectorXcd pts(4);
  pts << cage.z[0], cage.z[2], cd(0, -1), cd(1, 0.5);
  CHECK(generalized_cauchy(rc, pts).allFinite());
  CHECK(generalized_cauchy_d1(rc, pts).allFinite());
  Eigen::VectorXcd out(1);
  out << cd(1.5, 0);
  CHECK_THROWS_AS(generalized_cauchy(rc, out), InputError);
}
