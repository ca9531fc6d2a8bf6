#include "conformal/boundary_quadrature.hpp"

#include <cmath>
#include <vector>

namespace deform {
namespace {
constexpr double kPi = 3.14159265358979323846;

/// Gauss-Legendre nodes and weights on (0, 1), by Newton's iteration on P_n.
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1;
      dp = n * (t * p1 - p0) / (t * t - 1);
      const double dt = p1 / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    {
      double p0 = 1, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1;
      dp = n * (t * p1 - p0) / (t * t - 1);
    }
    x[n - 1 - i] = 0.5 * (1 + t);
    w[n - 1 - i] = 1.0 / ((1 - t * t) * dp * dp);  // 2/((1-t^2) P'^2) on (-1,1), halved for (0,1)
  }
}
}  // namespace

BoundaryQuadrature sample_pieces(const RefinedCage& rc, int per_piece) {
  per_piece = std::max(1, per_piece);
  const long r = rc.z.size(), k = r * per_piece;
  std::vector<double> x, wt;
  gauss_legendre(per_piece, x, wt);
  BoundaryQuadrature q;
  q.w.resize(k);
  q.weight.resize(k);
  q.piece.resize(k);
  q.t.resize(k);
  long i = 0;
  for (long j = 0; j < r; ++j) {
    const std::complex<double> a = rc.z[j], b = rc.z[(j + 1) % r];
    const double len = std::abs(b - a);
    for (int g = 0; g < per_piece; ++g, ++i) {
      q.w[i] = a + x[g] * (b - a);
      q.weight[i] = wt[g] * len;
      q.piece[i] = static_cast<int>(j);
      q.t[i] = x[g];
    }
  }
  return q;
}

Eigen::VectorXd vertex_arclength(const RefinedCage& rc) {
  const long r = rc.z.size();
  Eigen::VectorXd s(r + 1);
  s[0] = 0;
  for (long j = 0; j < r; ++j) s[j + 1] = s[j] + std::abs(rc.z[(j + 1) % r] - rc.z[j]);
  return s;
}

Eigen::MatrixXd theta_sampling(const RefinedCage& rc, const BoundaryQuadrature& q) {
  const long p = rc.singular.size(), k = q.w.size(), r = rc.z.size();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(k, 2 * p);
  if (p == 0) return S;
  const Eigen::VectorXd sv = vertex_arclength(rc);
  const double perimeter = sv[r];
  for (long i = 0; i < k; ++i) {
    const long j = q.piece[i];
    const double pos = sv[j] + q.t[i] * (sv[j + 1] - sv[j]);
    // the singular vertex at or before this sample (cyclically)
    long a = p - 1;
    for (long c = 0; c < p; ++c)
      if (rc.vertex_of[c] <= j) a = c;
    const long b = (a + 1) % p;
    double start = sv[rc.vertex_of[a]], end = sv[rc.vertex_of[b]];
    double here = pos;
    if (end <= start) end += perimeter;  // the arc wraps past refined vertex 0 (or p == 1)
    if (here < start) here += perimeter;
    const double mu = (here - start) / (end - start);
    S(i, 2 * a + 1) += 1 - mu;  // theta^+ of the singular vertex the arc leaves
    S(i, 2 * b) += mu;          // theta^- of the one it reaches
  }
  return S;
}

Eigen::MatrixXd hat_sampling(const Cage& cage, const RefinedCage& rc, const BoundaryQuadrature& q) {
  const long n = cage.z.size(), k = q.w.size();
  Eigen::MatrixXd Hm = Eigen::MatrixXd::Zero(k, n);
  for (long i = 0; i < k; ++i) {
    const long e = rc.edge[q.piece[i]], f = (e + 1) % n;
    const std::complex<double> A = cage.z[f] - cage.z[e];
    const double t = std::real((q.w[i] - cage.z[e]) / A);
    Hm(i, e) += 1 - t;
    Hm(i, f) += t;
  }
  return Hm;
}

}  // namespace deform

namespace deform {

Eigen::MatrixXd gauss_integration(int per_piece) {
  std::vector<double> x, w;
  gauss_legendre(per_piece, x, w);
  const int n = per_piece;
  // P_k(2t - 1) at the nodes, and its integral from 0: (P_{k+1} - P_{k-1}) / (2 (2k + 1)), x for k = 0
  Eigen::MatrixXd V(n, n), I(n, n);
  for (int i = 0; i < n; ++i) {
    const double u = 2 * x[i] - 1;
    std::vector<double> P(n + 1);
    P[0] = 1;
    if (n >= 1) P[1] = u;
    for (int k = 1; k < n; ++k) P[k + 1] = ((2 * k + 1) * u * P[k] - k * P[k - 1]) / (k + 1);
    for (int k = 0; k < n; ++k) {
      V(i, k) = P[k];
      I(i, k) = k == 0 ? x[i] : (P[k + 1] - P[k - 1]) / (2.0 * (2 * k + 1));
    }
  }
  // V^{-1} = diag(2k + 1) V^T diag(w): discrete orthogonality of Legendre polynomials under the rule
  Eigen::MatrixXd Vinv(n, n);
  for (int k = 0; k < n; ++k)
    for (int g = 0; g < n; ++g) Vinv(k, g) = (2 * k + 1) * V(g, k) * w[g];
  return I * Vinv;
}

Eigen::VectorXcd integrate_along_boundary(const RefinedCage& rc, const BoundaryQuadrature& q, const Eigen::MatrixXd& W,
                                         const Eigen::VectorXcd& fprime) {
  const long r = rc.z.size(), per = W.rows(), k = q.w.size();
  std::vector<double> x, wt;
  gauss_legendre(static_cast<int>(per), x, wt);
  Eigen::VectorXcd f(k);
  Eigen::VectorXd pos(k);
  std::complex<double> start = 0;
  double arc = 0;
  for (long j = 0; j < r; ++j) {
    const std::complex<double> E = rc.z[(j + 1) % r] - rc.z[j];
    const double len = std::abs(E);
    const auto fp = fprime.segment(j * per, per);
    std::complex<double> total = 0;
    for (long i = 0; i < per; ++i) {
      std::complex<double> acc = 0;
      for (long g = 0; g < per; ++g) acc += W(i, g) * fp[g];
      f[j * per + i] = start + E * acc;
      pos[j * per + i] = arc + x[i] * len;
      total += wt[i] * fp[i];
    }
    start += E * total;
    arc += len;
  }
  // start is now the loop's closure error
  for (long i = 0; i < k; ++i) f[i] -= start * (pos[i] / arc);
  return f;
}

}  // namespace deform
