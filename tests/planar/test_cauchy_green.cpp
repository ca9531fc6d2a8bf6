#include <catch2/catch.hpp>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "fixtures.hpp"
#include "planar/cauchy_green.hpp"

using namespace deform;
using deform::test::cd;

namespace {

/// Cauchy integral (eq. 3.7) of the piecewise-linear boundary function with vertex values f,
/// by composite 5-point Gauss-Legendre quadrature: 4000 panels (20,000 points) per edge.
cd cauchy_integral(const Cage& cage, const Eigen::VectorXcd& f, cd z) {
  static const double x[5] = {0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                              0.9061798459386640};
  static const double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                              0.2369268850561891, 0.2369268850561891};
  const long n = cage.z.size();
  const int panels = 4000;
  cd sum = 0;
  for (long j = 0; j < n; ++j) {
    const cd a = cage.z[j], b = cage.z[(j + 1) % n];
    for (int p = 0; p < panels; ++p)
      for (int q = 0; q < 5; ++q) {
        const double t = (p + 0.5 + 0.5 * x[q]) / panels;
        const cd wpt = a + t * (b - a);
        const cd fw = f[j] + t * (f[(j + 1) % n] - f[j]);
        sum += 0.5 * w[q] / panels * (b - a) * fw / (wpt - z);  // dw = (b - a) dt
      }
  }
  return sum / cd(0, 2 * kPi);
}

double max_abs(const Eigen::VectorXcd& v) { return v.cwiseAbs().maxCoeff(); }
}  // namespace

TEST_CASE("Cauchy-Green coordinates equal the Cauchy integral of a piecewise-linear function") {
  // quadrature of eq. 3.7 with 20,000 Gauss points per edge is the independent oracle
  const Cage cage = make_cage(test::concave_points(), "");
  const Eigen::VectorXcd z = test::points_inside(cage, 25, 5.0);
  Eigen::VectorXcd f(cage.z.size());
  for (long j = 0; j < f.size(); ++j) f[j] = cd(std::cos(1.3 * j) * 40, std::sin(0.7 * j * j) * 25);
  const Eigen::VectorXcd g = cauchy_green(cage, z) * f;
  for (long i = 0; i < z.size(); ++i) {
    INFO("point " << i);
    CHECK(std::abs(g[i] - cauchy_integral(cage, f, z[i])) < 1e-9 * max_abs(f));
  }
}

TEST_CASE("Cauchy-Green coordinates have constant and linear precision inside and on the cage") {
  for (const auto& pts : {test::concave_points(), test::giraffe_points()}) {
    const Cage cage = make_cage(pts, "");
    const double s = cage_scale(cage);
    Eigen::VectorXcd z(0);
    const Eigen::VectorXcd in = test::points_inside(cage, 300), on = test::boundary_points(cage);
    z.resize(in.size() + on.size());
    z << in, on;
    const Eigen::MatrixXcd C = cauchy_green(cage, z);
    REQUIRE(C.allFinite());
    const Eigen::VectorXcd sum = C.rowwise().sum(), lin = C * cage.z;
    CHECK(max_abs(sum - Eigen::VectorXcd::Ones(z.size())) < 1e-12);
    CHECK(max_abs(lin - z) < 1e-12 * s);
  }
}

TEST_CASE("Cauchy-Green values on the cage are the limits from inside") {
  // approach each boundary point along the inward normal: C(z + i*eps*edge) -> C(z), error O(eps log eps)
  const Cage cage = make_cage(test::concave_points(), "");
  const long n = cage.z.size();
  for (long j = 0; j < n; ++j) {
    const cd a = cage.z[j], b = cage.z[(j + 1) % n];
    for (double t : {0.3, 0.5, 0.9}) {
      Eigen::VectorXcd z(2);
      z[0] = a + t * (b - a);
      z[1] = z[0] + cd(0, 1e-9) * (b - a);  // left of a counter-clockwise edge = inside
      const Eigen::MatrixXcd C = cauchy_green(cage, z);
      INFO("edge " << j << " t " << t);
      CHECK((C.row(0) - C.row(1)).cwiseAbs().maxCoeff() < 1e-6);
    }
    // at a vertex: approach along the bisector of the interior angle
    const cd p = cage.z[(j + n - 1) % n];
    cd dir = (b - a) / std::abs(b - a) + (p - a) / std::abs(p - a);
    if (std::abs(dir) < 1e-9) dir = cd(0, 1) * (b - a);
    dir /= std::abs(dir);
    Eigen::VectorXcd z(2);
    z[0] = a;
    z[1] = a + 1e-9 * dir;
    Eigen::VectorXd inside(1);
    if (!inside_cage(cage, z.tail(1))[0]) z[1] = a - 1e-9 * dir;  // a reflex vertex: bisector points out
    const Eigen::MatrixXcd C = cauchy_green(cage, z);
    INFO("vertex " << j);
    CHECK((C.row(0) - C.row(1)).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("Cauchy-Green coordinates reproduce similarities exactly") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const cd a = 1.7 * std::exp(cd(0, 0.9)), b(-30, 412);
  const Eigen::VectorXcd target = (a * cage.z.array() + b).matrix();
  Eigen::VectorXcd z(0);
  const Eigen::VectorXcd in = test::points_inside(cage, 200), on = test::boundary_points(cage);
  z.resize(in.size() + on.size());
  z << in, on;
  const Eigen::VectorXcd g = cauchy_green(cage, z) * target;
  const Eigen::VectorXcd expect = (a * z.array() + b).matrix();
  CHECK(max_abs(g - expect) < 1e-10 * max_abs(expect));
}

TEST_CASE("Cauchy-Green derivatives match finite differences of the coordinates") {
  // holomorphic, so d/dz = d/dx: central differences with h = 1e-4 of the cage scale
  const Cage cage = make_cage(test::concave_points(), "");
  const double h = 1e-4 * cage_scale(cage);
  const Eigen::VectorXcd z = test::points_inside(cage, 40, 10.0);
  const Eigen::VectorXcd zp = (z.array() + h).matrix(), zm = (z.array() - h).matrix();
  const Eigen::MatrixXcd C0 = cauchy_green(cage, z), Cp = cauchy_green(cage, zp), Cm = cauchy_green(cage, zm);
  const Eigen::MatrixXcd D1 = cauchy_green_d1(cage, z), D1p = cauchy_green_d1(cage, zp), D1m = cauchy_green_d1(cage, zm);
  const Eigen::MatrixXcd D2 = cauchy_green_d2(cage, z), D2p = cauchy_green_d2(cage, zp), D2m = cauchy_green_d2(cage, zm);
  const Eigen::MatrixXcd D3 = cauchy_green_d3(cage, z);
  auto rel = [](const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
    return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
  };
  CHECK(rel((Cp - Cm) / (2 * h), D1) < 1e-6);
  // O((h/d)^2) too: below 1e-6 under g++ -O2, 1.8e-6 under clang -O1 (the sanitizer build); a wrong formula is O(1)
  CHECK(rel((D1p - D1m) / (2 * h), D2) < 1e-5);
  CHECK(rel((D2p - D2m) / (2 * h), D3) < 2e-5);  // O((h/d)^2) with d >= 10 px to the cage
  CHECK(rel((Cp - 2 * C0 + Cm) / (h * h), D2) < 1e-4);  // the second difference, independently of D1
}

TEST_CASE("Cauchy-Green derivative coordinates satisfy their precision identities, also on open edges") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const long n = cage.z.size();
  std::vector<cd> pts;
  for (long j = 0; j < n; ++j)
    for (double t : {0.01, 0.5, 0.97}) pts.push_back((1 - t) * cage.z[j] + t * cage.z[(j + 1) % n]);
  Eigen::VectorXcd z(0);
  const Eigen::VectorXcd in = test::points_inside(cage, 100);
  const Eigen::VectorXcd on = Eigen::Map<Eigen::VectorXcd>(pts.data(), pts.size());
  z.resize(in.size() + on.size());
  z << in, on;
  const Eigen::MatrixXcd D1 = cauchy_green_d1(cage, z), D2 = cauchy_green_d2(cage, z), D3 = cauchy_green_d3(cage, z);
  REQUIRE(D1.allFinite());
  const double s1 = D1.cwiseAbs().maxCoeff(), s2 = D2.cwiseAbs().maxCoeff(), s3 = D3.cwiseAbs().maxCoeff();
  CHECK(max_abs(D1.rowwise().sum()) < 1e-12 * s1);
  CHECK(max_abs(D1 * cage.z - Eigen::VectorXcd::Ones(z.size())) < 1e-10);
  CHECK(max_abs(D2.rowwise().sum()) < 1e-12 * s2);
  CHECK(max_abs(D2 * cage.z) < 1e-12 * s2 * cage_scale(cage));
  CHECK(max_abs(D3.rowwise().sum()) < 1e-12 * s3);
  CHECK(max_abs(D3 * cage.z) < 1e-12 * s3 * cage_scale(cage));
  // the open-edge first-derivative limit equals the value approached from inside
  Eigen::VectorXcd pair(2);
  pair[0] = 0.5 * (cage.z[3] + cage.z[4]);
  pair[1] = pair[0] + cd(0, 1e-9) * (cage.z[4] - cage.z[3]);
  const Eigen::MatrixXcd P = cauchy_green_d1(cage, pair);
  CHECK((P.row(0) - P.row(1)).cwiseAbs().maxCoeff() < 1e-5 * s1);
}

TEST_CASE("Cauchy-Green refuses points outside the cage, and derivatives at vertices") {
  const Cage cage = make_cage(test::concave_points(), "");
  Eigen::VectorXcd out(2);
  out << cage.z[0] + cd(1, 1), cd(2.6, 2.5) * 37.0 + cd(12, -5);  // inside, then in the notch
  try {
    cauchy_green(cage, out);
    FAIL("accepted a point outside");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("point 1") != std::string::npos);
  }
  CHECK_THROWS_AS(cauchy_green_d1(cage, cage.z.head(1)), InputError);
  CHECK_NOTHROW(cauchy_green(cage, cage.z));
}

TEST_CASE("Cauchy-Green boundary values equal the closed forms of Appendix B") {
  // the thesis's limit formulas for C_j on the edges e_j = (z_{j-1}, z_j), e_{j+1} and at z_{j-1}, z_{j+1}
  Eigen::VectorXcd p(6);
  p << cd(0, 0), cd(5, -1), cd(9, 2), cd(8, 6), cd(3, 7), cd(-1, 3);  // convex: principal logs suffice
  const Cage cage = make_cage(p, "");
  const long n = cage.z.size();
  const cd i2pi(0, 2 * kPi), ipi(0, kPi);
  for (long j = 0; j < n; ++j) {
    const long jm = (j + n - 1) % n, jp = (j + 1) % n;
    const cd Aj = cage.z[j] - cage.z[jm], Aj1 = cage.z[jp] - cage.z[j];
    for (double t : {0.2, 0.5, 0.85}) {
      Eigen::VectorXcd z(2);
      z[0] = cage.z[jm] * (1 - t) + cage.z[j] * t;  // on e_j
      z[1] = cage.z[j] * (1 - t) + cage.z[jp] * t;  // on e_{j+1}
      const Eigen::MatrixXcd C = cauchy_green(cage, z);
      const cd on_ej = ((1.0 + (1 - t) * Aj / Aj1) * std::log(1.0 + Aj1 / ((1 - t) * Aj)) +
                        t * (std::log((1 - t) / t) + ipi)) / i2pi;
      const cd on_ej1 = ((1 - t) * (std::log((1 - t) / t) + ipi) -
                         (1.0 + t * Aj1 / Aj) * std::log(1.0 + Aj / (t * Aj1))) / i2pi;
      INFO("j " << j << " t " << t);
      CHECK(std::abs(C(0, j) - on_ej) < 1e-13);
      CHECK(std::abs(C(1, j) - on_ej1) < 1e-13);
    }
    Eigen::VectorXcd v(2);
    v << cage.z[jm], cage.z[jp];
    const Eigen::MatrixXcd C = cauchy_green(cage, v);
    CHECK(std::abs(C(0, j) - (1.0 + Aj / Aj1) * std::log(1.0 + Aj1 / Aj) / i2pi) < 1e-13);
    CHECK(std::abs(C(1, j) + (1.0 + Aj1 / Aj) * std::log(1.0 + Aj / Aj1) / i2pi) < 1e-13);
    // at z_j: ln(|A_{j+1}|/|A_j|) + i*angle, where the angle z_{j-1} z_j z_{j+1} is measured on the
    // outer side, 2 pi minus the interior angle (the value the limit from inside and linear precision
    // at the vertex require; for the square's corner, 3 pi / 2)
    double interior = std::arg(-Aj / Aj1);
    if (interior <= 0) interior += 2 * kPi;
    const Eigen::MatrixXcd Cv = cauchy_green(cage, cage.z.segment(j, 1));
    CHECK(std::abs(Cv(0, j) - cd(std::log(std::abs(Aj1) / std::abs(Aj)), 2 * kPi - interior) / i2pi) < 1e-13);
  }
}
