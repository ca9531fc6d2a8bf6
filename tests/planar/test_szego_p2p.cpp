#include <catch2/catch.hpp>

#include "fixtures.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/p2p.hpp"
#include "planar/quality.hpp"
#include "planar/szego.hpp"

using namespace deform;
using deform::test::cd;

namespace {
double max_abs(const Eigen::VectorXcd& v) { return v.cwiseAbs().maxCoeff(); }

Eigen::VectorXcd inside_and_on(const Cage& cage, int count) {
  const Eigen::VectorXcd in = test::points_inside(cage, count), on = test::boundary_points(cage);
  Eigen::VectorXcd z(in.size() + on.size());
  z << in, on;
  return z;
}

/// A smooth non-similar deformation of the cage: bend and stretch.
Eigen::VectorXcd bent(const Cage& cage) {
  Eigen::VectorXcd f(cage.z.size());
  const double s = cage_scale(cage);
  for (long j = 0; j < f.size(); ++j) {
    const cd z = cage.z[j];
    f[j] = cd(1.3 * z.real(), 0.8 * z.imag() + 0.15 * s * std::sin(3.0 * z.real() / s));
  }
  return f;
}
}  // namespace

TEST_CASE("the Szegő matrix has rows summing to 1 and reproduces the cage, M z = z") {
  for (const auto& pts : {test::concave_points(), test::giraffe_points()}) {
    const Cage cage = make_cage(pts, "");
    const Eigen::MatrixXcd M = szego_matrix(cage, 16);
    REQUIRE(M.rows() == cage.z.size());
    REQUIRE(M.cols() == cage.z.size());
    CHECK(max_abs(M.rowwise().sum() - Eigen::VectorXcd::Ones(M.rows())) < 1e-10);
    CHECK(max_abs(M * cage.z - cage.z) < 1e-10 * cage_scale(cage));
  }
}

TEST_CASE("Szegő coordinates have constant and linear precision and reproduce similarities") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::MatrixXcd G = cauchy_green(cage, inside_and_on(cage, 200)) * szego_matrix(cage);
  const Eigen::VectorXcd z = inside_and_on(cage, 200);
  CHECK(max_abs(G.rowwise().sum() - Eigen::VectorXcd::Ones(z.size())) < 1e-10);
  CHECK(max_abs(G * cage.z - z) < 1e-10 * cage_scale(cage));
  const cd a = 0.6 * std::exp(cd(0, -2.1)), b(500, -3);
  const Eigen::VectorXcd expect = (a * z.array() + b).matrix();
  CHECK(max_abs(G * (a * cage.z.array() + b).matrix() - expect) < 1e-10 * max_abs(expect));
}

TEST_CASE("Szegő fits a target cage at least as well as Cauchy-Green") {
  // measured at 24 samples per edge, not the 16 the Szegő least squares was fitted on
  for (const auto& pts : {test::concave_points(), test::giraffe_points()}) {
    const Cage cage = make_cage(pts, "");
    const Eigen::VectorXcd f = bent(cage);
    const BoundaryFit fit = make_boundary_fit(cage, 24);
    const FitError cg = fit_error(fit, f, f);
    const FitError sz = fit_error(fit, f, szego_matrix(cage, 16) * f);
    INFO("Cauchy-Green mean " << cg.mean << " max " << cg.max << "; Szegő mean " << sz.mean << " max " << sz.max);
    CHECK(sz.mean < cg.mean);
    // the arc-length RMS is what eq. 3.10 minimizes: Szegő must win it on any sampling
    auto rms = [&](const Eigen::VectorXcd& c) {
      const Eigen::VectorXd d2 = (fit.C * c - sample_values(fit.samples, f)).cwiseAbs2();
      return std::sqrt(d2.dot(fit.samples.length) / fit.samples.length.sum());
    };
    CHECK(rms(szego_matrix(cage, 16) * f) < 0.9 * rms(f));
    // an exact similarity target is fitted exactly by both
    const Eigen::VectorXcd sim = (cd(0, 2) * cage.z.array() + cd(3, 4)).matrix();
    CHECK(fit_error(fit, sim, szego_matrix(cage, 16) * sim).max < 1e-9 * cage_scale(cage));
  }
}

TEST_CASE("P2P coordinates have constant and linear precision and reproduce similarities") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::VectorXcd r = test::points_inside(cage, 9, 3.0, 99);
  for (double lambda : {1e-4, 0.1, 3.0}) {
    const Eigen::MatrixXcd N = p2p_matrix(cage, r, lambda);
    REQUIRE(N.rows() == cage.z.size());
    REQUIRE(N.cols() == r.size());
    INFO("lambda " << lambda);
    CHECK(max_abs(N.rowwise().sum() - Eigen::VectorXcd::Ones(N.rows())) < 1e-9);
    CHECK(max_abs(N * r - cage.z) < 1e-9 * cage_scale(cage));
    const Eigen::VectorXcd z = inside_and_on(cage, 150);
    const Eigen::MatrixXcd P = cauchy_green(cage, z) * N;
    CHECK(max_abs(P.rowwise().sum() - Eigen::VectorXcd::Ones(z.size())) < 1e-9);
    CHECK(max_abs(P * r - z) < 1e-9 * cage_scale(cage));
    const cd a = 1.4 * std::exp(cd(0, 0.3)), b(-7, 70);
    const Eigen::VectorXcd expect = (a * z.array() + b).matrix();
    CHECK(max_abs(P * (a * r.array() + b).matrix() - expect) < 1e-10 * max_abs(expect));
  }
}

TEST_CASE("P2P with a small smoothness weight meets its control points closely") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::VectorXcd r = test::points_inside(cage, 8, 5.0, 3);
  Eigen::VectorXcd q = r;
  for (long i = 0; i < q.size(); ++i) q[i] += cd(12 * std::cos(i * 1.7), 9 * std::sin(i * 2.3));  // pixels
  auto miss = [&](double lambda) {
    return max_abs(cauchy_green(cage, r) * (p2p_matrix(cage, r, lambda) * q) - q);
  };
  // measured on this cage: lambda 1e-4 -> 6.8 px, 1e-5 -> 0.67, 1e-6 -> 0.014, 1e-7 -> 1.5e-4, 0 -> 4e-11
  // (the miss falls as lambda^2; the corner terms of the g'' integral make "small" small)
  const double small = miss(1e-7), large = miss(1.0);
  INFO("max control miss: lambda 1e-6 -> " << small << " px, lambda 1 -> " << large << " px");
  CHECK(small < 1e-3);     // well below a pixel for displacements of ~12 px
  CHECK(large > 10 * small);  // the smoothness term is what trades the fit away
}
