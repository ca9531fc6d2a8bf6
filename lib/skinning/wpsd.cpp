#include "skinning/wpsd.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/parallel.hpp"

namespace deform {

Eigen::RowVectorXd pose_row(const Eigen::MatrixXd& rotvecs) {
  Eigen::RowVectorXd r(rotvecs.rows() * 3);
  for (Eigen::Index b = 0; b < rotvecs.rows(); ++b) r.segment<3>(3 * b) = rotvecs.row(b);
  return r;
}

Eigen::MatrixXd joint_influences(const Eigen::MatrixXd& H, const Eigen::VectorXi& bone_parent, double floor) {
  Eigen::MatrixXd omega = H;
  for (Eigen::Index k = 0; k < H.cols(); ++k)
    if (bone_parent(k) >= 0) omega.col(k) += H.col(bone_parent(k));
  for (Eigen::Index m = 0; m < omega.rows(); ++m) {
    const double s = omega.row(m).sum();
    if (s > 0) omega.row(m) /= s;
    omega.row(m) = (1 - floor) * omega.row(m).array() + floor / double(omega.cols());
  }
  return omega;
}

namespace {
/// <a, b>_m for bone-major pose rows.
double inner(const double* omega, int bones, const double* a, const double* b) {
  double s = 0;
  for (int k = 0; k < bones; ++k)
    s += omega[k] * (a[3 * k] * b[3 * k] + a[3 * k + 1] * b[3 * k + 1] + a[3 * k + 2] * b[3 * k + 2]);
  return s;
}
}  // namespace

WpsdModel wpsd_model(const Eigen::MatrixXd& omega, const Eigen::MatrixXd& poses) {
  WpsdModel m;
  const int D = static_cast<int>(poses.rows()), B = static_cast<int>(omega.cols()), n = D + 1;
  m.examples = D;
  m.bones = B;
  m.omega = omega;
  m.poses = poses;
  const Eigen::Index rows = omega.rows();
  m.gram_pinv.setZero(rows, D * D);
  m.gram_diag.setZero(rows, D);
  m.rbf.setZero(rows, n * n);
  m.width.setZero(rows);
  // Row-major copy so each pose is contiguous.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> P = poses;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W = omega;
  parallel_for(rows, 256, [&](long begin, long end) {
    for (long r = begin; r < end; ++r) {
      const double* w = W.row(r).data();
      Eigen::MatrixXd G(D, D);
      for (int j = 0; j < D; ++j)
        for (int l = 0; l <= j; ++l) G(j, l) = G(l, j) = inner(w, B, P.row(j).data(), P.row(l).data());
      // Pseudo-inverse: poses that coincide for this element (or are all rest) share their weight.
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(G);
      const double top = eig.eigenvalues().cwiseAbs().maxCoeff();
      Eigen::VectorXd inv = Eigen::VectorXd::Zero(D);
      for (int j = 0; j < D; ++j)
        if (top > 0 && eig.eigenvalues()(j) > 1e-10 * top) inv(j) = 1.0 / eig.eigenvalues()(j);
      const Eigen::MatrixXd Gp = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
      for (int j = 0; j < D; ++j) {
        m.gram_diag(r, j) = G(j, j);
        for (int l = 0; l < D; ++l) m.gram_pinv(r, j + D * l) = Gp(j, l);
      }
      // What the linear term leaves at the examples (pose 0 = rest): rho(l, j) = delta_lj - a_lin_j(P_l).
      Eigen::MatrixXd rho = Eigen::MatrixXd::Identity(n, n);
      for (int l = 1; l <= D; ++l) {
        const Eigen::VectorXd beta = Gp * G.col(l - 1);
        rho(l, 0) -= 1.0 - beta.sum();
        for (int j = 1; j <= D; ++j) rho(l, j) -= beta(j - 1);
      }
      rho(0, 0) -= 1.0;  // at the rest pose k = 0: a_lin = e_0
      if (rho.cwiseAbs().maxCoeff() < 1e-9) continue;
      // Pairwise distances between the D+1 poses.
      Eigen::MatrixXd dist = Eigen::MatrixXd::Zero(n, n);
      double sum = 0;
      int count = 0;
      for (int l = 0; l < n; ++l)
        for (int j = 0; j < l; ++j) {
          const double d2 = (l ? G(l - 1, l - 1) : 0) + (j ? G(j - 1, j - 1) : 0) - 2 * (l && j ? G(l - 1, j - 1) : 0);
          dist(l, j) = dist(j, l) = std::sqrt(std::max(d2, 0.0));
          if (dist(l, j) > 0) sum += dist(l, j), ++count;
        }
      if (count == 0) continue;
      const double sigma = sum / count;
      Eigen::MatrixXd Phi(n, n);
      for (int l = 0; l < n; ++l)
        for (int j = 0; j < n; ++j) Phi(l, j) = std::exp(-std::pow(dist(l, j) / sigma, 2)) + (l == j ? 1e-10 : 0);
      const Eigen::MatrixXd C = Phi.ldlt().solve(rho);
      m.width(r) = sigma;
      for (int l = 0; l < n; ++l)
        for (int j = 0; j < n; ++j) m.rbf(r, l + n * j) = C(l, j);
    }
  });
  return m;
}

Eigen::MatrixXd wpsd_weights(const WpsdModel& m, const Eigen::MatrixXd& pose) {
  const int D = m.examples, B = m.bones, n = D + 1;
  const Eigen::RowVectorXd x = pose_row(pose);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> P = m.poses;
  Eigen::MatrixXd a(m.rows(), n);
  parallel_for(m.rows(), 256, [&](long begin, long end) {
    std::vector<double> w(B), k(D), beta(D), d(n);
    for (long r = begin; r < end; ++r) {
      for (int b = 0; b < B; ++b) w[b] = m.omega(r, b);
      for (int j = 0; j < D; ++j) k[j] = inner(w.data(), B, P.row(j).data(), x.data());
      double sum = 0;
      for (int j = 0; j < D; ++j) {
        beta[j] = 0;
        for (int l = 0; l < D; ++l) beta[j] += m.gram_pinv(r, j + D * l) * k[l];
        sum += beta[j];
      }
      a(r, 0) = 1.0 - sum;
      for (int j = 0; j < D; ++j) a(r, j + 1) = beta[j];
      if (m.width(r) > 0) {
        const double xx = inner(w.data(), B, x.data(), x.data());
        d[0] = xx;
        for (int j = 0; j < D; ++j) d[j + 1] = xx - 2 * k[j] + m.gram_diag(r, j);
        for (int l = 0; l < n; ++l) {
          const double phi = std::exp(-std::max(d[l], 0.0) / (m.width(r) * m.width(r)));
          for (int j = 0; j < n; ++j) a(r, j) += m.rbf(r, l + n * j) * phi;
        }
      }
    }
  });
  return a;
}

}  // namespace deform
