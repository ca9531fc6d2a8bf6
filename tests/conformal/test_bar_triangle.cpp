// Thesis Figure 4.9: the sinusoidal bar mapped onto a triangle by a target cage (4.7.2), every
// vertex singular. The cage and target are built here the way data-gen/bar_triangle.py builds the
// configs/bar-triangle-* jobs, and the frames between the bar (key 1) and the triangle (key 8) are
// checked as the pipeline makes them (theta blended linearly, 4.3.3): the image of every cage edge is
// straight with the prescribed direction, and f' never vanishes inside.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "conformal/angle_prescription.hpp"
#include "conformal/boundary_quadrature.hpp"
#include "conformal/conformal_map.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "fixtures.hpp"
#include "planar/map_points.hpp"

using namespace deform;
using namespace deform::test;

namespace {

/// Points distributed along the segment a -> b by their own arc length (bar_triangle.py on_polyline).
std::vector<cd> on_segment(const std::vector<cd>& points, cd a, cd b) {
  std::vector<double> d{0};
  for (size_t i = 1; i < points.size(); ++i) d.push_back(d.back() + std::abs(points[i] - points[i - 1]));
  std::vector<cd> out;
  for (double s : d) out.push_back(a + (s / d.back()) * (b - a));
  return out;
}

/// The bar (16 segments per long side, amplitude 10, two periods) and its triangle, counter-clockwise.
void bar_and_triangle(Eigen::VectorXcd& bar, Eigen::VectorXcd& triangle) {
  const int segments = 16, m = segments + 1;
  const auto wave = [](double x) { return 10.0 * std::sin(2 * kPi * 2 * x / 400.0); };
  std::vector<cd> cage;
  for (int i = 0; i <= segments; ++i) cage.emplace_back(50 + 400.0 * i / segments, 310 + wave(400.0 * i / segments));
  for (int i = segments; i >= 0; --i) cage.emplace_back(50 + 400.0 * i / segments, 110 + wave(400.0 * i / segments));
  const cd left(50, 330), right(450, 330), apex(250, 20);
  std::vector<cd> target = on_segment({cage.begin(), cage.begin() + m}, left, right);
  std::vector<cd> rest(cage.begin() + m - 1, cage.end());
  rest.push_back(cage[0]);
  const int half = m / 2;
  const std::vector<cd> up = on_segment({rest.begin(), rest.begin() + half + 2}, right, apex);
  const std::vector<cd> down = on_segment({rest.begin() + half + 1, rest.end()}, apex, left);
  target.insert(target.end(), up.begin() + 1, up.end());
  target.insert(target.end(), down.begin() + 1, down.end() - 1);
  REQUIRE(target.size() == cage.size());
  const long n = static_cast<long>(cage.size());
  bar.resize(n);
  triangle.resize(n);
  for (long i = 0; i < n; ++i) {  // reversed: counter-clockwise in (x, y)
    bar[i] = cage[n - 1 - i];
    triangle[i] = target[n - 1 - i];
  }
}

}  // namespace

TEST_CASE("bar to triangle (Figure 4.9): straight image edges with the prescribed directions, f' != 0, every frame") {
  Eigen::VectorXcd bar, triangle;
  bar_and_triangle(bar, triangle);
  const Cage cage = make_cage(bar, "bar");
  REQUIRE(!cage.was_clockwise);
  const long n = cage.z.size();
  Eigen::VectorXi all(n);
  for (long i = 0; i < n; ++i) all[i] = static_cast<int>(i);
  const Eigen::VectorXd key = theta_from_target_cage(cage, all, triangle, Eigen::VectorXd());
  // Graded toward the corners the key changes (as the conformal method does for a target cage): the
  // bar's four corners (two of them flattened onto the triangle's sides: f' ~ r^1.43 and r^0.70) and
  // the apex (f' ~ r^-0.64).
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::graded;
  opt.pieces = 136;
  opt.levels = 8;
  opt.corners = changed_corners(cage, all, {Eigen::VectorXd::Zero(2 * n), key});
  CHECK(opt.corners == std::vector<int>{0, 8, 16, 17, 33});
  // The two corners the key opens (f' ~ r^1.43 and r^0.70 vanishes there): the antiderivative's fit
  // weighs their neighbourhoods up, as the conformal method does (BAR_UNWEIGHTED=1 leaves it out, to
  // see the test fail: 77 degrees on edge 0).
  if (!std::getenv("BAR_UNWEIGHTED")) opt.vanishing = vanishing_exponents(cage, all, {Eigen::VectorXd::Zero(2 * n), key});
  {
    std::vector<int> opened;
    for (long v = 0; v < n; ++v)
      if (opt.vanishing.size() == size_t(n) && opt.vanishing[v] > 0.1) opened.push_back(static_cast<int>(v));
    if (!std::getenv("BAR_UNWEIGHTED")) CHECK(opened == std::vector<int>{0, 16});
  }
  // Edge points away from the ends (5% of the edge each side: within it, at the two flattened
  // corners, f' vanishes like r^1.43 and its direction is that of the fit's error, not of theta;
  // the positions there are checked below), and interior points.
  constexpr int kPerEdge = 91;
  Eigen::VectorXcd edge(n * kPerEdge);
  for (long e = 0; e < n; ++e)
    for (int q = 0; q < kPerEdge; ++q)
      edge[e * kPerEdge + q] = cage.z[e] + (0.05 + 0.9 * q / (kPerEdge - 1.0)) * (cage.z[(e + 1) % n] - cage.z[e]);
  const Eigen::VectorXcd inner = points_inside(cage, 400, 0.5, 3);
  // Mapped positions along every whole edge, ends included (the cage vertices themselves).
  constexpr int kWhole = 41;
  Eigen::VectorXcd whole(n * kWhole);
  for (long e = 0; e < n; ++e)
    for (int q = 0; q < kWhole; ++q)
      whole[e * kWhole + q] = cage.z[e] + (double(q) / (kWhole - 1)) * (cage.z[(e + 1) % n] - cage.z[e]);
  const ConformalPrecompute pre = build_conformal(cage, all, opt, whole);
  const Eigen::MatrixXcd D_edge = generalized_cauchy_d1(pre.refined, edge);
  const Eigen::MatrixXcd D_inner = generalized_cauchy_d1(pre.refined, inner);
  // The bar's top corners 0 and 16 become straight points of the triangle's sides: f' vanishes
  // there (gamma = 1.43 and 0.70). Without the fit's weights toward them, its direction on the edges
  // into them near the corner is the fit's error (edge 0, 26 px long: 77 degrees at 5% of it from the
  // corner in the last frame); with them, every edge is checked alike.
  double worst_direction = 0, worst_offset = 0, min_modulus = 1e300;
  for (int frame = 1; frame <= 8; ++frame) {
    const double mu = (frame - 1) / 7.0;
    const Eigen::VectorXd theta = mu * key;
    Placement pl;
    pl.mode = Placement::Mode::fit_cage;
    pl.cage = (1 - mu) * bar + mu * triangle;
    const Eigen::VectorXcd c = conformal_coefficients(pre, theta, pl);
    const Eigen::VectorXcd fp = D_edge * c;
    const Eigen::VectorXcd w = map_points(pre.coords, c);
    std::vector<double> deviation(n, 0), offset(n, 0);
    for (long e = 0; e < n; ++e) {
      // the prescribed direction of image edge e: the source edge turned by theta^+ of vertex e
      // (= theta^- of vertex e + 1, a straight target edge)
      REQUIRE(theta[2 * e + 1] == Approx(theta[2 * ((e + 1) % n)]).margin(1e-12));
      const double want = std::arg(cage.z[(e + 1) % n] - cage.z[e]) + theta[2 * e + 1];
      for (int q = 0; q < kPerEdge; ++q)
        deviation[e] = std::max(deviation[e],  // the image tangent f'(w) (dw/|dw|) against the prescribed one
                                std::abs(std::remainder(std::arg(fp[e * kPerEdge + q]) - theta[2 * e + 1], 2 * kPi)));
      // positions: distance from the line through the mapped edge's start in the prescribed
      // direction, relative to the mapped edge's length
      const cd a = w[e * kWhole], dir = std::polar(1.0, want);
      const double length = std::abs(w[e * kWhole + kWhole - 1] - a);
      for (int q = 0; q < kWhole; ++q)
        offset[e] = std::max(offset[e], std::abs(std::imag((w[e * kWhole + q] - a) / dir)) / length);
    }
    const double modulus = std::min((D_inner * c).cwiseAbs().minCoeff(), fp.cwiseAbs().minCoeff());
    double frame_direction = 0;
    for (long e = 0; e < n; ++e) frame_direction = std::max(frame_direction, deviation[e] * 180 / kPi);
    const double frame_offset = *std::max_element(offset.begin(), offset.end());
    std::printf("bar to triangle frame %d: max edge direction deviation %.3g deg, max offset from the line %.3g of the"
                " edge, min |f'| %.3g (all 34 edges)\n", frame, frame_direction,
                frame_offset, modulus);
    if (frame == 8) {
      std::printf("  per edge (deg):");
      for (double d : deviation) std::printf(" %.2f", d * 180 / kPi);
      std::printf("\n  per edge offset from the line (of the edge):");
      for (double d : offset) std::printf(" %.1e", d);
      std::printf("\n  prescribed directions (deg):");
      for (long e = 0; e < n; ++e) std::printf(" %.1f", (std::arg(cage.z[(e + 1) % n] - cage.z[e]) + theta[2 * e + 1]) * 180 / kPi);
      std::printf("\n");
    }
    worst_direction = std::max(worst_direction, frame_direction);
    worst_offset = std::max(worst_offset, frame_offset);
    min_modulus = std::min(min_modulus, modulus);
  }
  // Tolerances from what the discretisation reaches (136 uniform pieces, 8 graded levels at the
  // five corners, s = 474): the direction of f' is within 0.76 degrees of theta on every edge in
  // every frame, the four into the flattened corners included (the worst, edge 14 next to corner 16
  // and edge 0 into corner 0 in the last frame; 0.1 degrees along the base), and no mapped edge point
  // is farther than 0.61% of its edge's length from the prescribed line. Without the fit's weights
  // toward the opened corners (BAR_UNWEIGHTED=1), edge 0 is 77 degrees off 5% of it from corner 0;
  // without the corner-aware quadrature of f' and the equal-weight fit (conformal_map.cpp) the other
  // edges reached 4.1 degrees and a point 30% of its edge off the line; the configs' former 136
  // uniform pieces, 8 folds. min |f'| > 0 at interior and edge points.
  CHECK(worst_direction < 1.0);
  CHECK(worst_offset < 8e-3);
  CHECK(min_modulus > 0);
}

// The product rule integrating f' ~ t^a (1 - t)^b at a changed corner, against closed forms: the
// Beta function for the whole piece, t^(a+1) / (a+1) up to each node, and a polynomial factor h
// (measured relative error 4e-10 at a = -0.64, 7e-10 at a = b = -0.9: far below the 1e-5 of the fit).
TEST_CASE("singular_integration integrates t^a (1 - t)^b times a polynomial exactly") {
  const int per = 8;
  // the Gauss-Legendre nodes of sample_pieces, from a one-piece refined cage's samples
  const Cage cage = square();
  const RefinedCage rc = refine_cage(cage, Eigen::VectorXi(), RefineOptions::Mode::uniform, 4, 0, 0.35);
  const BoundaryQuadrature q = sample_pieces(rc, per);
  Eigen::VectorXd x(per);
  for (int g = 0; g < per; ++g) x[g] = q.t[g];
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{-0.64, 0}, {1.43, 0}, {0, -0.36}, {-0.5, 0.7}, {-0.9, -0.9}}) {
    INFO("a = " << a << ", b = " << b);
    const Eigen::MatrixXd M = singular_integration(per, a, b);
    const double beta = std::tgamma(a + 1) * std::tgamma(b + 1) / std::tgamma(a + b + 2);
    CHECK(M.row(per).sum() == Approx(beta).epsilon(1e-8));
    // h(t) = t^2: int_0^1 t^(a+2) (1-t)^b = B(a + 3, b + 1)
    const double beta2 = std::tgamma(a + 3) * std::tgamma(b + 1) / std::tgamma(a + b + 4);
    CHECK(M.row(per).dot(x.cwiseAbs2()) == Approx(beta2).epsilon(1e-8));
    if (b == 0)
      for (int i = 0; i < per; ++i) CHECK(M.row(i).sum() == Approx(std::pow(x[i], a + 1) / (a + 1)).epsilon(1e-8));
  }
}
