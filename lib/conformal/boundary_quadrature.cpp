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

Eigen::MatrixXd singular_integration(int per_piece, double ga, double gb) {
  std::vector<double> x, w, gx, gw;
  gauss_legendre(per_piece, x, w);
  gauss_legendre(10, gx, gw);
  const int n = per_piece;
  // l_g(t) = prod_{h != g} (t - x_h) / (x_g - x_h)
  const auto lagrange = [&](double t, std::vector<double>& l) {
    for (int g = 0; g < n; ++g) {
      double v = 1;
      for (int h = 0; h < n; ++h)
        if (h != g) v *= (t - x[h]) / (x[g] - x[h]);
      l[g] = v;
    }
  };
  std::vector<double> l(n);
  // int over [a, b] of omega l_g by a 10-point rule (omega smooth there), added to row. The
  // interval is given by its distances from the singular end it may lie next to (u from 0, or from 1
  // when from_end): 1 - 2^-59 rounds to 1, so omega's factor at that end takes the distance itself.
  const auto add_plain = [&](double u0, double u1, bool from_end, Eigen::Ref<Eigen::RowVectorXd> row) {
    for (size_t i = 0; i < gx.size(); ++i) {
      const double u = u0 + gx[i] * (u1 - u0);  // distance from 0 (or from 1)
      const double t = from_end ? 1 - u : u, rest = from_end ? u : 1 - u;
      lagrange(t, l);
      const double w = gw[i] * (u1 - u0) * std::pow(from_end ? rest : t, from_end ? gb : ga) *
                       std::pow(from_end ? t : rest, from_end ? ga : gb);
      for (int g = 0; g < n; ++g) row[g] += w * l[g];
    }
  };
  constexpr int kLevels = 60;
  // [a, b] with a singular end: geometric pieces toward it, and the last 2^-60 of it in closed form
  // (omega ~ s^gamma there, l_g and the other factor constant to first order)
  const auto add_graded = [&](double a, double b, bool toward_a, double gamma, Eigen::Ref<Eigen::RowVectorXd> row) {
    const double len = b - a;
    double far = 1;
    for (int level = 0; level < kLevels; ++level) {
      const double near = far * 0.5;
      if (toward_a)
        add_plain(a + near * len, a + far * len, false, row);
      else
        add_plain((1 - b) + near * len, (1 - b) + far * len, true, row);  // b = 1
      far = near;
    }
    const double eps = far * len;
    lagrange(toward_a ? a : b, l);
    const double tail = std::pow(eps, gamma + 1) / (gamma + 1);
    for (int g = 0; g < n; ++g) row[g] += tail * l[g];
  };
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> seg =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>::Zero(n + 1, n);  // row i: int over [x_{i-1}, x_i], x_{-1} = 0, x_n = 1
  for (int i = 0; i <= n; ++i) {
    const double a = i == 0 ? 0 : x[i - 1], b = i == n ? 1 : x[i];
    if (i == 0 && ga != 0)
      add_graded(a, b, true, ga, seg.row(i));
    else if (i == n && gb != 0)
      add_graded(a, b, false, gb, seg.row(i));
    else
      add_plain(a, b, false, seg.row(i));
  }
  Eigen::MatrixXd M(n + 1, n);
  M.row(0) = seg.row(0);
  for (int i = 1; i <= n; ++i) M.row(i) = M.row(i - 1) + seg.row(i);
  return M;
}

Eigen::VectorXcd integrate_along_boundary(const RefinedCage& rc, const BoundaryQuadrature& q, const Eigen::MatrixXd& W,
                                         const Eigen::VectorXcd& fprime, const Eigen::VectorXd& exponent) {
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
    const double ga = exponent.size() == r ? exponent[j] : 0, gb = exponent.size() == r ? exponent[(j + 1) % r] : 0;
    std::complex<double> total = 0;
    if (ga != 0 || gb != 0) {
      // product integration: f' = omega h, h = f' / omega interpolated at the nodes
      const Eigen::MatrixXd M = singular_integration(static_cast<int>(per), ga, gb);
      Eigen::VectorXcd h(per);
      for (long g = 0; g < per; ++g) h[g] = fp[g] / (std::pow(x[g], ga) * std::pow(1 - x[g], gb));
      for (long i = 0; i < per; ++i) {
        f[j * per + i] = start + E * (M.row(i) * h)(0, 0);
        pos[j * per + i] = arc + x[i] * len;
      }
      total = (M.row(per) * h)(0, 0);
    } else {
      for (long i = 0; i < per; ++i) {
        std::complex<double> acc = 0;
        for (long g = 0; g < per; ++g) acc += W(i, g) * fp[g];
        f[j * per + i] = start + E * acc;
        pos[j * per + i] = arc + x[i] * len;
        total += wt[i] * fp[i];
      }
    }
    start += E * total;
    arc += len;
  }
  // start is now the loop's closure error
  for (long i = 0; i < k; ++i) f[i] -= start * (pos[i] / arc);
  return f;
}

}  // namespace deform
