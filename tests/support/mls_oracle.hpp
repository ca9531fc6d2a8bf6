#pragma once
// Moving least squares at one point v solved as what it is defined to be (Schaefer, McPhail, Warren
// 2006, eq. 1): the map l_v of the variant's class minimising sum_i w_i |l_v(p_i) - q_i|^2, weights
// w_i = 1 / |p_i - v|^(2 alpha), then f(v) = l_v(v). Independent of the closed forms in
// lib/planar: affine and similarity are generic weighted linear least squares (Eigen's column-pivoted
// QR on the 6 or 4 unknowns of x M + T, with M = [[a, b], [-b, a]] for a similarity); rigid is a search
// over the rotation angle (dense samples, then golden-section refinement of the best bracket), the
// translation being the weighted mean residual for a fixed rotation. Row vectors, as in the paper.
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <string>

namespace deform_test {

inline Eigen::VectorXd mls_oracle_weights(const Eigen::VectorXcd& p, std::complex<double> v, double alpha) {
  Eigen::VectorXd w(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) w[i] = 1.0 / std::pow(std::norm(p[i] - v), alpha);
  return w;
}

/// Affine: unknowns (M00, M10, M01, M11, Tx, Ty); (x M)_x = x0 M00 + x1 M10, (x M)_y = x0 M01 + x1 M11.
inline std::complex<double> mls_oracle_affine(const Eigen::VectorXcd& p, const Eigen::VectorXcd& q,
                                              std::complex<double> v, double alpha) {
  const Eigen::VectorXd w = mls_oracle_weights(p, v, alpha);
  const Eigen::Index n = p.size();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 6);
  Eigen::VectorXd b(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = std::sqrt(w[i]);
    A.row(2 * i) << s * p[i].real(), s * p[i].imag(), 0, 0, s, 0;
    A.row(2 * i + 1) << 0, 0, s * p[i].real(), s * p[i].imag(), 0, s;
    b[2 * i] = s * q[i].real();
    b[2 * i + 1] = s * q[i].imag();
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  return {v.real() * x[0] + v.imag() * x[1] + x[4], v.real() * x[2] + v.imag() * x[3] + x[5]};
}

/// Similarity: unknowns (a, b, Tx, Ty), x M = (x0 a - x1 b, x0 b + x1 a).
inline std::complex<double> mls_oracle_similarity(const Eigen::VectorXcd& p, const Eigen::VectorXcd& q,
                                                  std::complex<double> v, double alpha) {
  const Eigen::VectorXd w = mls_oracle_weights(p, v, alpha);
  const Eigen::Index n = p.size();
  Eigen::MatrixXd A(2 * n, 4);
  Eigen::VectorXd b(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = std::sqrt(w[i]);
    A.row(2 * i) << s * p[i].real(), -s * p[i].imag(), s, 0;
    A.row(2 * i + 1) << s * p[i].imag(), s * p[i].real(), 0, s;
    b[2 * i] = s * q[i].real();
    b[2 * i + 1] = s * q[i].imag();
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  return {v.real() * x[0] - v.imag() * x[1] + x[2], v.real() * x[1] + v.imag() * x[0] + x[3]};
}

/// Rigid: for a rotation angle t (x R = x e^{i t} as complex numbers) the best translation is
/// T = sum w (q - p R) / sum w; E(t) = sum w |p R + T - q|^2 minimised over t in [-pi, pi).
inline std::complex<double> mls_oracle_rigid(const Eigen::VectorXcd& p, const Eigen::VectorXcd& q,
                                             std::complex<double> v, double alpha) {
  const Eigen::VectorXd w = mls_oracle_weights(p, v, alpha);
  const double ws = w.sum();
  auto fit = [&](double t, std::complex<double>& T) {
    const std::complex<double> r = std::polar(1.0, t);
    T = 0;
    for (Eigen::Index i = 0; i < p.size(); ++i) T += w[i] * (q[i] - p[i] * r);
    T /= ws;
    double e = 0;
    for (Eigen::Index i = 0; i < p.size(); ++i) e += w[i] * std::norm(p[i] * r + T - q[i]);
    return e;
  };
  const double pi = std::acos(-1.0);
  const int samples = 720;
  std::complex<double> T;
  int best = 0;
  double best_e = fit(-pi, T);
  for (int k = 1; k < samples; ++k) {
    const double e = fit(-pi + 2 * pi * k / samples, T);
    if (e < best_e) best_e = e, best = k;
  }
  double lo = -pi + 2 * pi * (best - 1) / samples, hi = -pi + 2 * pi * (best + 1) / samples;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (fit(a, T) < fit(b, T)) hi = b;
    else lo = a;
  }
  const double t = 0.5 * (lo + hi);
  fit(t, T);
  return v * std::polar(1.0, t) + T;
}

inline std::complex<double> mls_oracle(const std::string& variant, const Eigen::VectorXcd& p, const Eigen::VectorXcd& q,
                                       std::complex<double> v, double alpha) {
  if (variant == "affine") return mls_oracle_affine(p, q, v, alpha);
  if (variant == "rigid") return mls_oracle_rigid(p, q, v, alpha);
  return mls_oracle_similarity(p, q, v, alpha);
}

}  // namespace deform_test
