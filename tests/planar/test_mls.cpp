#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "fixtures.hpp"
#include "core/parallel.hpp"
#include "planar/mls.hpp"
#include "planar/quality.hpp"

using namespace deform;
using deform::test::cd;

namespace {
/// Schaefer, McPhail, Warren 2006, section 2.2 (similarity deformations), written from the paper with
/// real 2-vectors and 2x2 matrices, independently of the complex form:
///   f_s(v) = sum_i q^_i (A_i / mu_s) + q*,  A_i = w_i [p^_i; -p^_i⊥] [v - p*; -(v - p*)⊥]^T,
///   mu_s = sum_i w_i p^_i p^_i^T,  (x, y)⊥ = (-y, x),  q^_i a row vector.
Eigen::RowVector2d schaefer_similarity(const std::vector<Eigen::RowVector2d>& p, const std::vector<Eigen::RowVector2d>& q,
                                       const Eigen::RowVector2d& v, double alpha) {
  const size_t n = p.size();
  std::vector<double> w(n);
  double ws = 0;
  Eigen::RowVector2d ps(0, 0), qs(0, 0);
  for (size_t i = 0; i < n; ++i) {
    w[i] = 1.0 / std::pow((p[i] - v).squaredNorm(), alpha);
    ws += w[i];
    ps += w[i] * p[i];
    qs += w[i] * q[i];
  }
  ps /= ws;
  qs /= ws;
  auto perp = [](const Eigen::RowVector2d& a) { return Eigen::RowVector2d(-a(1), a(0)); };
  double mu = 0;
  for (size_t i = 0; i < n; ++i) mu += w[i] * (p[i] - ps).squaredNorm();
  Eigen::RowVector2d f = qs;
  const Eigen::RowVector2d vp = v - ps;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::RowVector2d ph = p[i] - ps, qh = q[i] - qs;
    Eigen::Matrix2d L, R;
    L.row(0) = ph;
    L.row(1) = -perp(ph);
    R.row(0) = vp;
    R.row(1) = -perp(vp);
    const Eigen::Matrix2d A = w[i] * L * R.transpose();
    f += qh * A / mu;
  }
  return f;
}

struct Setup {
  Eigen::VectorXcd p, q, z;
};
Setup setup(int controls, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 400);
  Setup s;
  s.p.resize(controls);
  s.q.resize(controls);
  for (int i = 0; i < controls; ++i) {
    s.p[i] = cd(u(rng), u(rng));
    s.q[i] = s.p[i] + cd(u(rng) / 10 - 20, u(rng) / 10 - 20);
  }
  s.z.resize(300);
  for (int i = 0; i < 300; ++i) s.z[i] = cd(u(rng) * 1.2 - 40, u(rng) * 1.2 - 40);
  return s;
}
double max_abs(const Eigen::VectorXcd& v) { return v.cwiseAbs().maxCoeff(); }
}  // namespace

TEST_CASE("MLS coordinates and the direct warp equal Schaefer et al.'s similarity formula") {
  for (double alpha : {1.0, 0.75, 2.0}) {
    const Setup s = setup(12, 5);
    std::vector<Eigen::RowVector2d> P, Q;
    for (long i = 0; i < s.p.size(); ++i) {
      P.emplace_back(s.p[i].real(), s.p[i].imag());
      Q.emplace_back(s.q[i].real(), s.q[i].imag());
    }
    const Eigen::VectorXcd by_coords = mls_coordinates(s.p, s.z, alpha) * s.q;
    const Eigen::VectorXcd direct = mls_warp(s.p, s.q, s.z, alpha);
    for (long i = 0; i < s.z.size(); ++i) {
      const Eigen::RowVector2d f = schaefer_similarity(P, Q, Eigen::RowVector2d(s.z[i].real(), s.z[i].imag()), alpha);
      INFO("alpha " << alpha << " point " << i);
      CHECK(std::abs(by_coords[i] - cd(f(0), f(1))) < 1e-11 * max_abs(s.q));  // relative to the ~500 px coordinates
      CHECK(std::abs(direct[i] - cd(f(0), f(1))) < 1e-11 * max_abs(s.q));
    }
  }
}

TEST_CASE("MLS coordinates have constant and linear precision and reproduce similarities") {
  const Setup s = setup(9, 11);
  const Eigen::MatrixXcd M = mls_coordinates(s.p, s.z);
  CHECK(max_abs(M.rowwise().sum() - Eigen::VectorXcd::Ones(s.z.size())) < 1e-12);
  CHECK(max_abs(M * s.p - s.z) < 1e-10);
  const cd a = 0.7 * std::exp(cd(0, 1.1)), b(33, -12);
  const Eigen::VectorXcd expect = (a * s.z.array() + b).matrix();
  const Eigen::VectorXcd q = (a * s.p.array() + b).matrix();
  CHECK(max_abs(M * q - expect) < 1e-10 * max_abs(expect));
  CHECK(max_abs(mls_warp(s.p, q, s.z) - expect) < 1e-10 * max_abs(expect));
  // also on a cage's vertices and edges (MLS ignores the cage; these are just more points)
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::VectorXcd on = test::boundary_points(cage);
  const Eigen::MatrixXcd Mb = mls_coordinates(s.p, on);
  CHECK(max_abs(Mb.rowwise().sum() - Eigen::VectorXcd::Ones(on.size())) < 1e-12);
  CHECK(max_abs(Mb * s.p - on) < 1e-10);
}

TEST_CASE("MLS interpolates its control points exactly, never NaN, and is continuous there") {
  const Setup s = setup(7, 2);
  const Eigen::MatrixXcd M = mls_coordinates(s.p, s.p);
  CHECK(M.allFinite());
  CHECK((M - Eigen::MatrixXcd::Identity(7, 7)).cwiseAbs().maxCoeff() == 0);
  for (double alpha : {1.0, 0.75, 2.0}) {
    INFO("alpha " << alpha);
    const Eigen::VectorXcd g = mls_warp(s.p, s.q, s.p, alpha);
    REQUIRE(g.allFinite());
    CHECK(max_abs(g - s.q) < 1e-12 * max_abs(s.q));
    CHECK((mls_coordinates(s.p, s.p, alpha) - Eigen::MatrixXcd::Identity(7, 7)).cwiseAbs().maxCoeff() == 0);
  }
  // a grid that passes exactly through a control point
  Eigen::VectorXcd p = s.p;
  p[0] = cd(10, 20);
  const Eigen::VectorXcd grid = mls_warp_grid(p, s.q, cd(0, 0), 1.0, 32, 32);
  REQUIRE(grid.allFinite());
  CHECK(std::abs(grid[20 * 32 + 10] - s.q[0]) < 1e-12 * max_abs(s.q));
  // approaching the control, the warp tends to its target
  Eigen::VectorXcd near(1);
  near[0] = p[0] + cd(1e-7, -1e-7);
  CHECK(std::abs(mls_warp(p, s.q, near)[0] - s.q[0]) < 1e-5);
  CHECK(std::abs((mls_coordinates(p, near) * s.q)[0] - s.q[0]) < 1e-5);
}

TEST_CASE("the MLS grid warp equals the point warp, for any thread count") {
  const Setup s = setup(64, 9);
  const int w = 53, h = 41;
  Eigen::VectorXcd pts(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) pts[y * w + x] = cd(-3.0, 5.0) + 7.5 * cd(x, y);
  const Eigen::VectorXcd a = mls_warp_grid(s.p, s.q, cd(-3.0, 5.0), 7.5, w, h);
  CHECK(max_abs(a - mls_warp(s.p, s.q, pts)) == 0);
  CHECK(max_abs(a - mls_coordinates(s.p, pts) * s.q) < 1e-9);
  set_thread_count(1);
  const Eigen::VectorXcd one = mls_warp_grid(s.p, s.q, cd(-3.0, 5.0), 7.5, w, h);
  set_thread_count(0);
  CHECK((one - a).cwiseAbs().maxCoeff() == 0);
}

TEST_CASE("MLS is not conformal: its distortion exceeds 1, a similarity's is 1") {
  const Setup s = setup(10, 4);
  Eigen::VectorXcd fz, fzb;
  mls_wirtinger(s.p, s.q, s.z.head(50), 1.0, fz, fzb);
  CHECK(conformal_distortion(fz, fzb) > 1.001);
  const Eigen::VectorXcd sim = (cd(0.5, 2) * s.p.array() + cd(1, 1)).matrix();
  mls_wirtinger(s.p, sim, s.z.head(50), 1.0, fz, fzb);
  CHECK(conformal_distortion(fz, fzb) == Approx(1.0).margin(1e-6));
}

TEST_CASE("MLS refuses a single or repeated control point") {
  Eigen::VectorXcd one(1), same(3);
  one << cd(1, 1);
  same << cd(1, 1), cd(1, 1), cd(1, 1);
  // the job parser refuses these naming the field: here a broken contract
  CHECK_THROWS_AS(mls_coordinates(one, one), InternalError);
  CHECK_THROWS_AS(mls_warp(same, same, one), InternalError);
}
