// |f'| and the conformal distortion of a piecewise-linear planar map (preview/planar_vertex_scalars.hpp)
// against closed forms: a similarity has |f'| = its scale and distortion 1 everywhere; an affine map A
// has (sigma_1 + sigma_2) / 2 and sigma_1 / sigma_2 (singular values by Eigen's SVD, not by the
// Wirtinger formula); a flipped face gives NaN (drawn grey) at its corners only; a face of zero rest
// area takes no part.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "preview/planar_vertex_scalars.hpp"

using namespace deform;

namespace {

/// The unit square as an n x n grid, interior vertices jittered (a deterministic pseudo-random
/// offset of up to 0.3 cells) and each cell split along an alternating diagonal: no symmetry for
/// the averaging to lean on.
void jittered_square(int n, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize(n * n, 3);
  const double h = 1.0 / (n - 1);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const bool inner = i > 0 && j > 0 && i + 1 < n && j + 1 < n;
      const double dx = inner ? 0.3 * h * std::sin(12.9898 * i + 78.233 * j) : 0.0;
      const double dy = inner ? 0.3 * h * std::cos(39.3468 * i + 11.135 * j) : 0.0;
      V.row(j * n + i) << i * h + dx, j * h + dy, 0.0;
    }
  F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      if ((i + j) % 2 == 0) {
        F.row(f++) << a, b, c;
        F.row(f++) << a, c, d;
      } else {
        F.row(f++) << a, b, d;
        F.row(f++) << b, c, d;
      }
    }
}

/// x -> A x + t on the first two columns (z kept).
Eigen::MatrixXd affine(const Eigen::MatrixXd& V, const Eigen::Matrix2d& A, const Eigen::Vector2d& t) {
  Eigen::MatrixXd W = V;
  for (Eigen::Index i = 0; i < V.rows(); ++i) W.row(i).head<2>() = (A * V.row(i).head<2>().transpose() + t).transpose();
  return W;
}

}  // namespace

TEST_CASE("planar vertex scalars: a similarity has |f'| = s and distortion 1 at every vertex") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  jittered_square(9, V, F);
  for (const double theta : {0.0, 0.7, -2.9}) {
    for (const double s : {1.0, 0.35, 4.2}) {
      Eigen::Matrix2d A;
      A << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
      const Eigen::MatrixXd W = affine(V, s * A, Eigen::Vector2d(3.5, -1.25));
      const Eigen::VectorXd d = vertex_abs_derivative(V, W, F), k = vertex_conformal_distortion(V, W, F);
      INFO("theta " << theta << ", s " << s);
      REQUIRE(d.size() == V.rows());
      CHECK((d.array() - s).abs().maxCoeff() < 1e-12 * s);
      CHECK((k.array() - 1.0).abs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("planar vertex scalars: an affine map gives (sigma_1 + sigma_2) / 2 and sigma_1 / sigma_2") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  jittered_square(7, V, F);
  // diag(2, 1): f_z = 1.5, f_zbar = 0.5, so |f'| = 1.5 and distortion (1.5 + 0.5) / (1.5 - 0.5) = 2.
  const Eigen::MatrixXd W = affine(V, Eigen::Vector2d(2, 1).asDiagonal(), Eigen::Vector2d::Zero());
  CHECK((vertex_abs_derivative(V, W, F).array() - 1.5).abs().maxCoeff() < 1e-12);
  CHECK((vertex_conformal_distortion(V, W, F).array() - 2.0).abs().maxCoeff() < 1e-12);
  // Any orientation-preserving A: its singular values from the SVD.
  Eigen::Matrix2d A;
  A << 1.3, 0.4, -0.7, 0.9;
  REQUIRE(A.determinant() > 0);
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(A).singularValues();
  const Eigen::MatrixXd U = affine(V, A, Eigen::Vector2d(10, 20));
  CHECK((vertex_abs_derivative(V, U, F).array() - 0.5 * (sv[0] + sv[1])).abs().maxCoeff() < 1e-12);
  CHECK((vertex_conformal_distortion(V, U, F).array() - sv[0] / sv[1]).abs().maxCoeff() < 1e-12);
  // The per-face parts: |f_z| +- |f_zbar| are the singular values.
  Eigen::VectorXcd fz, fzbar;
  Eigen::VectorXd area;
  planar_face_wirtinger(V, U, F, fz, fzbar, area);
  CHECK(((fz.cwiseAbs() + fzbar.cwiseAbs()).array() - sv[0]).abs().maxCoeff() < 1e-12);
  CHECK(((fz.cwiseAbs() - fzbar.cwiseAbs()).array() - sv[1]).abs().maxCoeff() < 1e-12);
  CHECK(std::abs(area.sum() - 1.0) < 1e-12);  // the unit square
}

TEST_CASE("planar vertex scalars: a flipped face gives NaN distortion at its corners only") {
  // The unit square as two triangles; vertex 3 moved across the diagonal 0-2 flips face 1.
  Eigen::MatrixXd V(4, 3), W;
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  W = V;
  W.row(3) << 2, 0.5, 0;
  Eigen::VectorXcd fz, fzbar;
  Eigen::VectorXd area;
  planar_face_wirtinger(V, W, F, fz, fzbar, area);
  CHECK(std::abs(fzbar[1]) > std::abs(fz[1]));  // flipped: det J = |f_z|^2 - |f_zbar|^2 < 0
  const Eigen::VectorXd k = vertex_conformal_distortion(V, W, F);
  CHECK(k[1] == Approx(1.0).margin(1e-15));  // vertex 1 sees face 0 alone, the identity
  for (int v : {0, 2, 3}) CHECK(std::isnan(k[v]));
  // |f'| stays finite: vertex 3's is face 1's |f_z|; J of face 1 maps (1,1) -> (1,1), (0,1) -> (2,0.5).
  const Eigen::VectorXd d = vertex_abs_derivative(V, W, F);
  // J = [(1,1) (2,0.5)] [[1,0],[1,1]]^-1 (mapped edges times inverse rest edges), worked by hand; for a
  // flipped J the singular values are |f_zbar| +- |f_z|, so |f_z| = (sigma_1 - sigma_2) / 2.
  Eigen::Matrix2d J;
  J << -1, 2, 0.5, 0.5;
  const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
  CHECK(d[3] == Approx(0.5 * (sv[0] - sv[1])).epsilon(1e-12));
  CHECK(d.allFinite());
  // A collapsed face (all three corners on a line) has no finite distortion either.
  W = V;
  W.row(3) << 0.5, 0.5, 0;
  const Eigen::VectorXd c = vertex_conformal_distortion(V, W, F);
  CHECK(std::isnan(c[3]));
  CHECK(std::isfinite(c[1]));
}

TEST_CASE("planar vertex scalars: a face of zero rest area takes no part; a vertex of none gets NaN") {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  const int n = 6;
  jittered_square(n, V, F);
  // Two more faces: three corners on the bottom edge (collinear), and a vertex on its own used by a
  // face collapsed onto a point.
  V.conservativeResize(V.rows() + 1, 3);
  V.row(V.rows() - 1) << 0.5, 0.5, 0;
  F.conservativeResize(F.rows() + 2, 3);
  F.row(F.rows() - 2) << 0, 1, 2;
  const int lone = static_cast<int>(V.rows() - 1);
  F.row(F.rows() - 1) << lone, lone, lone;
  const Eigen::MatrixXd W = affine(V, 2.5 * Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, 1));
  const Eigen::VectorXd d = vertex_abs_derivative(V, W, F), k = vertex_conformal_distortion(V, W, F);
  for (Eigen::Index v = 0; v < lone; ++v) {
    CHECK(d[v] == Approx(2.5).epsilon(1e-12));
    CHECK(k[v] == Approx(1.0).epsilon(1e-12));
  }
  CHECK(std::isnan(d[lone]));
  CHECK(std::isnan(k[lone]));
}
