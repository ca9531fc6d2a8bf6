#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/poisson_stitch.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
// Oracle: the textbook per-triangle formula with angles from acos and cot = 1 / tan, accumulated
// into a dense matrix; independent of the library's (u.v)/|u x v| form and of Eigen's sparse assembly.
Eigen::MatrixXd dense_cot_laplacian(const TriMesh& m) {
  const int n = static_cast<int>(m.V.rows());
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int o = m.F(f, k), i = m.F(f, (k + 1) % 3), j = m.F(f, (k + 2) % 3);
      const Eigen::Vector3d u = (m.V.row(i) - m.V.row(o)).normalized(), v = (m.V.row(j) - m.V.row(o)).normalized();
      const double angle = std::acos(u.dot(v));
      const double w = 0.5 / std::tan(angle);
      L(i, j) -= w;
      L(j, i) -= w;
      L(i, i) += w;
      L(j, j) += w;
    }
  return L;
}
}  // namespace

TEST_CASE("cotangent Laplacian equals the per-triangle angle formula, with negative weights kept") {
  const TriMesh m = test::jittered_grid(6, 5, 0.9);
  const Eigen::MatrixXd L = Eigen::MatrixXd(cotangent_laplacian(m));
  const Eigen::MatrixXd ref = dense_cot_laplacian(m);
  REQUIRE((L - ref).cwiseAbs().maxCoeff() < 1e-12 * ref.cwiseAbs().maxCoeff());
  // the jitter makes obtuse angles: some off-diagonal entries must be positive (negative weight)
  bool negative_weight = false;
  for (int i = 0; i < L.rows(); ++i)
    for (int j = 0; j < L.cols(); ++j)
      if (i != j && L(i, j) > 1e-9) negative_weight = true;
  REQUIRE(negative_weight);
}

TEST_CASE("cotangent Laplacian is symmetric and annihilates constants") {
  const TriMesh m = test::tube(12, 6, 0.5, 2.0);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  const Eigen::MatrixXd D(L);
  REQUIRE((D - D.transpose()).cwiseAbs().maxCoeff() == 0.0);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m.V.rows());
  REQUIRE((L * ones).cwiseAbs().maxCoeff() < 1e-13 * D.diagonal().maxCoeff());
  // positive semi-definite sign convention: positive diagonal
  REQUIRE(D.diagonal().minCoeff() > 0);
}

TEST_CASE("cotangent Laplacian reproduces linear functions on a flat grid (zero flux inside)") {
  // For a planar mesh L * x is zero at interior vertices for any linear x (linear precision).
  const TriMesh m = test::jittered_grid(7, 7, 0.4);  // small enough that no face flips
  TriMesh flat = m;
  flat.V.col(2).setZero();
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(flat);
  const Eigen::VectorXd x = 2.0 * flat.V.col(0) - 0.7 * flat.V.col(1);
  const Eigen::VectorXd r = L * x;
  for (int j = 1; j < 7; ++j)
    for (int i = 1; i < 7; ++i) REQUIRE(std::abs(r(j * 8 + i)) < 1e-12);
}

TEST_CASE("a zero-area face is refused with its index instead of an infinite cotangent") {
  TriMesh d;
  d.V.resize(4, 3);
  d.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0;
  d.F.resize(2, 3);
  d.F << 0, 1, 3, 0, 1, 2;  // face 1 is collinear
  try {
    cotangent_laplacian(d, "bad.obj");
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    REQUIRE(msg.find("bad.obj") != std::string::npos);
    REQUIRE(msg.find("face 1") != std::string::npos);
    REQUIRE(msg.find("zero area") != std::string::npos);
    REQUIRE(e.exit_code() == 2);
  }
  d.F << 0, 1, 3, 0, 1, 7;  // index out of range
  REQUIRE_THROWS_AS(cotangent_laplacian(d), InputError);
}

TEST_CASE("divergence of the identity gradients equals L times the rest positions (L = G^T A G)") {
  // Oracle: the Laplacian assembled independently; the stitcher's per-corner gradients must agree.
  const TriMesh m = test::jittered_grid(6, 6, 0.8);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  PoissonStitcher ps(m, L, {0}, PinMode::kTranslation);
  const std::vector<Eigen::Matrix3d> I(m.F.rows(), Eigen::Matrix3d::Identity());
  const Eigen::MatrixXd b = ps.divergence(I);
  const Eigen::MatrixXd LV = L * m.V;
  REQUIRE((b - LV).cwiseAbs().maxCoeff() < 1e-12);
  // and for a general linear map A: div(A) = L V A^T
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, 0.0, 0.9, 0.4, 0.2, -0.5, 1.1;
  const std::vector<Eigen::Matrix3d> S(m.F.rows(), A);
  // the normal component of A's rows is invisible to a surface gradient; for this nearly flat mesh
  // compare on the flat version exactly
  TriMesh flat = m;
  flat.V.col(2).setZero();
  const Eigen::SparseMatrix<double> Lf = cotangent_laplacian(flat);
  PoissonStitcher pf(flat, Lf, {0}, PinMode::kTranslation);
  Eigen::Matrix3d Ap = A;
  Ap.col(2).setZero();  // z rows do not reach a z=0 mesh
  const Eigen::MatrixXd bf = pf.divergence(S);
  const Eigen::MatrixXd ref = Lf * flat.V * Ap.transpose();
  REQUIRE((bf - ref).cwiseAbs().maxCoeff() < 1e-12);
}
