#include "conformal/least_squares.hpp"

#include <Eigen/Householder>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "planar/map_points.hpp"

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

namespace {

// Columns of Q per block when Q is formed: a fixed size, so that every column is computed by the
// same kernel call whatever the thread count.
constexpr long kColumnBlock = 32;

/// The factors of A = Q R with Q's first s columns formed explicitly (blocked Householder products,
/// column blocks in parallel).
void factor_explicit(const Eigen::MatrixXcd& A, AntiderivativeSystem& a) {
  const long rows = A.rows(), s = A.cols();
  Eigen::HouseholderQR<Eigen::MatrixXcd> qr(A);
  a.r = qr.matrixQR().topLeftCorner(s, s).triangularView<Eigen::Upper>();
  a.q.resize(rows, s);
  const long blocks = (s + kColumnBlock - 1) / kColumnBlock;
  parallel_for(blocks, 1, [&](long b0, long b1) {
    for (long b = b0; b < b1; ++b) {
      const long c0 = b * kColumnBlock, len = std::min(kColumnBlock, s - c0);
      Eigen::MatrixXcd E = Eigen::MatrixXcd::Identity(rows, s).middleCols(c0, len);
      // Q e_c = H_0 ... H_c e_c: reflector j > c is zero on rows <= c, where e_c lives, so a block
      // of columns needs the reflectors up to its last column only (half the work on average)
      E.applyOnTheLeft(qr.householderQ().setLength(c0 + len));
      a.q.middleCols(c0, len) = E;
    }
  });
}

}  // namespace

AntiderivativeSystem factor_antiderivative(const Eigen::MatrixXcd& D, const Eigen::VectorXd& weight) {
  const long k = D.rows(), s = D.cols();
  AntiderivativeSystem a;
  a.sqrt_weight = weight.cwiseSqrt();
  Eigen::MatrixXcd A(k + 1, s);
  A.topRows(k) = a.sqrt_weight.asDiagonal() * D;
  const double scale = A.topRows(k).norm() / s;
  A.row(k).setConstant(scale);
  factor_explicit(A, a);
  return a;
}

AntiderivativeSystem factor_boundary_fit(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight) {
  AntiderivativeSystem a;
  a.sqrt_weight = weight.cwiseSqrt();
  // full column rank: a Cauchy transform vanishing on the whole boundary vanishes inside, and a
  // piecewise polynomial continuing holomorphically outside the cage and vanishing at infinity is 0
  factor_explicit(a.sqrt_weight.asDiagonal() * C, a);
  return a;
}

namespace {

/// y_c = q_c^H b for columns [c0, c1) of a column-major complex matrix of `rows` rows, as real dot
/// products on the interleaved (re, im) storage: Re y_c = q_c . b, Im y_c = q_c . bs with bs = (Im b,
/// -Re b) interleaved. No shuffles; four accumulators in a fixed order, so a column's bytes do not
/// depend on which thread computes it (no FMA: the vector and scalar tails round alike).
inline __attribute__((always_inline)) void adjoint_product(const double* q, long rows, const double* b,
                                                           const double* bs, long c0, long c1, double* y) {
  typedef double vec __attribute__((vector_size(32)));
  const long L = 2 * rows, LV = L / 8 * 8;
  for (long c = c0; c < c1; ++c) {
    const double* a = q + 2 * rows * c;
    vec r0 = {0, 0, 0, 0}, r1 = r0, i0 = r0, i1 = r0;
    long t = 0;
    for (; t < LV; t += 8) {
      vec a0, a1, b0, b1, s0, s1;
      __builtin_memcpy(&a0, a + t, sizeof a0);
      __builtin_memcpy(&a1, a + t + 4, sizeof a1);
      __builtin_memcpy(&b0, b + t, sizeof b0);
      __builtin_memcpy(&b1, b + t + 4, sizeof b1);
      __builtin_memcpy(&s0, bs + t, sizeof s0);
      __builtin_memcpy(&s1, bs + t + 4, sizeof s1);
      r0 += a0 * b0;
      r1 += a1 * b1;
      i0 += a0 * s0;
      i1 += a1 * s1;
    }
    const vec r = r0 + r1, i = i0 + i1;
    double re = (r[0] + r[1]) + (r[2] + r[3]), im = (i[0] + i[1]) + (i[2] + i[3]);
    for (; t < L; ++t) {
      re += a[t] * b[t];
      im += a[t] * bs[t];
    }
    y[2 * c] = re;
    y[2 * c + 1] = im;
  }
}

void adjoint_default(const double* q, long rows, const double* b, const double* bs, long c0, long c1, double* y) {
  adjoint_product(q, rows, b, bs, c0, c1, y);
}
__attribute__((target("avx2"))) void adjoint_avx2(const double* q, long rows, const double* b, const double* bs,
                                                  long c0, long c1, double* y) {
  adjoint_product(q, rows, b, bs, c0, c1, y);
}

}  // namespace

Eigen::VectorXcd antiderivative_solve(const AntiderivativeSystem& a, const Eigen::VectorXcd& fprime, double* residual) {
  const long k = a.sqrt_weight.size(), s = a.q.cols(), rows = a.q.rows();
  Eigen::VectorXcd b = Eigen::VectorXcd::Zero(rows), bs(rows);  // the gauge row's right-hand side is 0
  b.head(k) = a.sqrt_weight.cwiseProduct(fprime);
  for (long i = 0; i < rows; ++i) bs[i] = std::complex<double>(b[i].imag(), -b[i].real());
  // y = Q^H b, columns in fixed blocks on both cores
  Eigen::VectorXcd y(s);
  const auto kernel = __builtin_cpu_supports("avx2") ? &adjoint_avx2 : &adjoint_default;
  const double* qd = reinterpret_cast<const double*>(a.q.data());
  const double* bd = reinterpret_cast<const double*>(b.data());
  const double* bsd = reinterpret_cast<const double*>(bs.data());
  double* yd = reinterpret_cast<double*>(y.data());
  parallel_for(s, 16, [&](long c0, long c1) { kernel(qd, rows, bd, bsd, c0, c1, yd); });
  if (residual) {
    // |b - Q y| / |b|: the same streaming product as a frame's mapped points
    const double norm = b.norm();
    *residual = norm > 0 ? (b - map_points(a.q, y)).norm() / norm : 0;
  }
  return a.r.triangularView<Eigen::Upper>().solve(y);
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
