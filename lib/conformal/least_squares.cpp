#include "conformal/least_squares.hpp"

#include <Eigen/Householder>
#include <Eigen/QR>
#include <cmath>

namespace deform {

HilbertSystem factor_hilbert(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight) {
  const long k = C.rows(), s = C.cols();
  HilbertSystem h;
  h.sqrt_weight = weight.cwiseSqrt();
  Eigen::MatrixXd A(k + 1, 2 * s);
  for (long c = 0; c < s; ++c) {  // Re(C f) = Re C . Re f - Im C . Im f
    A.col(2 * c).head(k) = h.sqrt_weight.cwiseProduct(C.col(c).real());
    A.col(2 * c + 1).head(k) = -h.sqrt_weight.cwiseProduct(C.col(c).imag());
  }
  // the gauge row, scaled like a typical column so that it neither dominates nor vanishes
  const double scale = A.topRows(k).norm() / std::sqrt(2.0 * s) / std::sqrt(static_cast<double>(s));
  for (long c = 0; c < s; ++c) {
    A(k, 2 * c) = 0;
    A(k, 2 * c + 1) = scale;
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  h.qr = qr.matrixQR();
  h.hcoeffs = qr.hCoeffs();
  return h;
}

Eigen::MatrixXcd hilbert_solve(const HilbertSystem& h, const Eigen::MatrixXd& u) {
  const long k = h.sqrt_weight.size(), n = h.qr.cols(), s = n / 2;
  Eigen::MatrixXd b(k + 1, u.cols());
  b.topRows(k) = h.sqrt_weight.asDiagonal() * u;
  b.row(k).setZero();
  b.applyOnTheLeft(Eigen::HouseholderSequence<Eigen::MatrixXd, Eigen::VectorXd>(h.qr, h.hcoeffs).setLength(n).adjoint());
  const Eigen::MatrixXd x = h.qr.topLeftCorner(n, n).triangularView<Eigen::Upper>().solve(b.topRows(n));
  Eigen::MatrixXcd f(s, u.cols());
  for (long c = 0; c < s; ++c)
    for (long q = 0; q < u.cols(); ++q) f(c, q) = std::complex<double>(x(2 * c, q), x(2 * c + 1, q));
  return f;
}

AntiderivativeSystem factor_antiderivative(const Eigen::MatrixXcd& D, const Eigen::VectorXd& weight) {
  const long k = D.rows(), s = D.cols();
  AntiderivativeSystem a;
  a.sqrt_weight = weight.cwiseSqrt();
  Eigen::MatrixXcd A(k + 1, s);
  A.topRows(k) = a.sqrt_weight.asDiagonal() * D;
  const double scale = A.topRows(k).norm() / s;
  A.row(k).setConstant(scale);
  Eigen::HouseholderQR<Eigen::MatrixXcd> qr(A);
  a.qr = qr.matrixQR();
  a.hcoeffs = qr.hCoeffs();
  return a;
}

AntiderivativeSystem factor_boundary_fit(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight) {
  AntiderivativeSystem a;
  a.sqrt_weight = weight.cwiseSqrt();
  // full column rank: a Cauchy transform vanishing on the whole boundary vanishes inside, and a
  // piecewise polynomial continuing holomorphically outside the cage and vanishing at infinity is 0
  Eigen::HouseholderQR<Eigen::MatrixXcd> qr(a.sqrt_weight.asDiagonal() * C);
  a.qr = qr.matrixQR();
  a.hcoeffs = qr.hCoeffs();
  return a;
}

Eigen::VectorXcd antiderivative_solve(const AntiderivativeSystem& a, const Eigen::VectorXcd& fprime, double* residual) {
  const long k = a.sqrt_weight.size(), s = a.qr.cols(), rows = a.qr.rows();
  Eigen::VectorXcd b = Eigen::VectorXcd::Zero(rows);  // the gauge row's right-hand side is 0
  b.head(k) = a.sqrt_weight.cwiseProduct(fprime);
  // Q = H_0 ... H_{s-1} with the conjugated coefficients (as HouseholderQR::householderQ builds it)
  const Eigen::VectorXcd h = a.hcoeffs.conjugate();
  const double norm = b.norm();
  b.applyOnTheLeft(Eigen::HouseholderSequence<Eigen::MatrixXcd, Eigen::VectorXcd>(a.qr, h).setLength(s).adjoint());
  // the least-squares residual is the part of Q^H b below the first s rows
  if (residual) *residual = norm > 0 ? b.tail(rows - s).norm() / norm : 0;
  return a.qr.topLeftCorner(s, s).triangularView<Eigen::Upper>().solve(b.head(s));
}

double boundary_residual(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight, const Eigen::MatrixXcd& f,
                         const Eigen::MatrixXd& u) {
  (void)weight;
  const Eigen::MatrixXd g = (C * f).real();
  double worst = 0;
  for (long q = 0; q < u.cols(); ++q) {
    const double range = u.col(q).maxCoeff() - u.col(q).minCoeff();
    worst = std::max(worst, (g.col(q) - u.col(q)).cwiseAbs().maxCoeff() / (range > 0 ? range : 1.0));
  }
  return worst;
}

}  // namespace deform
