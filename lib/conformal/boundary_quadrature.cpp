#include "conformal/boundary_quadrature.hpp"

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "core/constants.hpp"

namespace deform {
namespace {

/// P_n'(t) by the three-term recurrence, P_n(t) to `pn` (Newton's step toward a root of P_n).
double legendre_derivative(int n, double t, double& pn) {
  double p0 = 1, p1 = t;
  for (int k = 2; k <= n; ++k) {
    const double p2 = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  if (n == 1) p0 = 1;
  pn = p1;
  return n * (t * p1 - p0) / (t * t - 1);
}

}  // namespace

void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.resize(n);
  w.resize(n);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double pn;
      dp = legendre_derivative(n, t, pn);
      const double dt = pn / dp;
      t -= dt;
      if (std::abs(dt) < 1e-16) break;
    }
    double pn;
    dp = legendre_derivative(n, t, pn);  // P_n' at the converged root, for its weight
    x[n - 1 - i] = 0.5 * (1 + t);
    w[n - 1 - i] = 1.0 / ((1 - t * t) * dp * dp);  // 2/((1-t^2) P'^2) on (-1,1), halved for (0,1)
  }
}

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

namespace {

/// The fixed part of singular_integration for one number of nodes: the quadrature points of every
/// interval between the nodes (and of the two end intervals graded toward their singular end) with
/// the Lagrange values there. Only the weight omega depends on the exponents, so a frame builds this
/// once and every changed piece then costs O(points n), without a pow or a Lagrange product per point.
struct ProductRule {
  int n = 0;
  std::vector<double> x;        ///< the n Gauss-Legendre nodes
  std::vector<double> base;     ///< per point: its Gauss weight times its interval's length
  std::vector<double> log_t;    ///< log of its distance from 0
  std::vector<double> log_rest; ///< log of its distance from 1 (from the distance itself near 1)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> L;  ///< points x n: l_g(t)
  std::vector<long> plain;      ///< n + 2 offsets: interval i's plain points are [plain[i], plain[i+1])
  long graded_a[2], graded_b[2];  ///< point ranges of interval 0 graded toward 0, interval n toward 1
  Eigen::RowVectorXd l_at_0, l_at_1;  ///< l_g(0), l_g(1) for the closed-form tails
  double eps_a = 0, eps_b = 0;  ///< the tails' lengths (2^-60 of the end interval)
};

constexpr int kRulePoints = 10;  // Gauss-Legendre points per interval (omega smooth there)
constexpr int kLevels = 60;      // geometric levels toward a singular end, the rest in closed form

/// Builds a ProductRule point by point: the Lagrange basis of the n nodes, and the rows of L that
/// grow with every quadrature point added.
class ProductRuleBuilder {
 public:
  explicit ProductRuleBuilder(int per_piece) {
    const int n = R.n = per_piece;
    gauss_legendre(n, R.x, w_);
    gauss_legendre(kRulePoints, gx_, gw_);
    const std::vector<double>& x = R.x;
    // l_g(t) = prod_{h != g} (t - x_h) / (x_g - x_h), in the first barycentric form ell(t) lambda_g /
    // (t - x_g), ell(t) = prod_h (t - x_h), lambda_g = 1 / prod_{h != g} (x_g - x_h): O(n) per point
    // (backward stable like the product form, Higham 2004)
    lambda_.resize(n);
    for (int g = 0; g < n; ++g) {
      double v = 1;
      for (int h = 0; h < n; ++h)
        if (h != g) v *= x[g] - x[h];
      lambda_[g] = 1 / v;
    }
  }

  /// The n Lagrange values l_g(t).
  void lagrange(double t, double* l) const {
    const int n = R.n;
    const std::vector<double>& x = R.x;
    double ell = 1;
    int at = -1;
    for (int h = 0; h < n; ++h) {
      ell *= t - x[h];
      if (t == x[h]) at = h;
    }
    for (int g = 0; g < n; ++g) l[g] = at >= 0 ? (g == at ? 1 : 0) : ell * lambda_[g] / (t - x[g]);
  }

  /// The points of [u0, u1], given by distances from the end they may lie next to (u from 0, or from
  /// 1 when from_end): 1 - 2^-59 rounds to 1, so the log at that end takes the distance itself.
  void add(double u0, double u1, bool from_end) {
    const int n = R.n;
    for (int i = 0; i < kRulePoints; ++i) {
      const double u = u0 + gx_[i] * (u1 - u0);
      const double t = from_end ? 1 - u : u;
      R.base.push_back(gw_[i] * (u1 - u0));
      R.log_t.push_back(from_end ? std::log1p(-u) : std::log(u));
      R.log_rest.push_back(from_end ? std::log(u) : std::log1p(-u));
      rows_.resize(rows_.size() + n);
      lagrange(t, rows_.data() + rows_.size() - n);
    }
  }

  long count() const { return static_cast<long>(R.base.size()); }

  /// [a, b] with a singular end: geometric pieces toward it; the points' range goes to `range`.
  /// @return  the closed-form tail's length
  double graded(double a, double b, bool toward_a, long range[2]) {
    range[0] = count();
    const double len = b - a;
    double far = 1;
    for (int level = 0; level < kLevels; ++level) {
      const double near = far * 0.5;
      if (toward_a)
        add(a + near * len, a + far * len, false);
      else
        add((1 - b) + near * len, (1 - b) + far * len, true);  // b = 1
      far = near;
    }
    range[1] = count();
    return far * len;
  }

  /// The rule: L from the rows, and the Lagrange values at both ends for the tails.
  ProductRule finish() {
    const int n = R.n;
    R.L = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(rows_.data(), count(), n);
    R.l_at_0.resize(n);
    R.l_at_1.resize(n);
    lagrange(0, R.l_at_0.data());
    lagrange(1, R.l_at_1.data());
    return std::move(R);
  }

  ProductRule R;

 private:
  std::vector<double> w_, gx_, gw_, lambda_;
  std::vector<double> rows_;  // L, row-major, grown per point
};

ProductRule product_rule(int per_piece) {
  ProductRuleBuilder b(per_piece);
  const int n = per_piece;
  const std::vector<double>& x = b.R.x;
  for (int i = 0; i <= n; ++i) {  // interval i: [x_{i-1}, x_i], x_{-1} = 0, x_n = 1
    b.R.plain.push_back(b.count());
    b.add(i == 0 ? 0 : x[i - 1], i == n ? 1 : x[i], false);
  }
  b.R.plain.push_back(b.count());
  b.R.eps_a = b.graded(0, x[0], true, b.R.graded_a);
  b.R.eps_b = b.graded(x[n - 1], 1, false, b.R.graded_b);
  return b.finish();
}

/// singular_integration on a prebuilt rule.
Eigen::MatrixXd product_integration(const ProductRule& R, double ga, double gb) {
  const int n = R.n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n);  // row i: int over [0, x_i], row n to 1
  Eigen::RowVectorXd seg(n);
  // int of omega l_g over the points [p0, p1): sum of base * omega * L (omega smooth there)
  const auto sum = [&](long p0, long p1) {
    seg.setZero();
    for (long p = p0; p < p1; ++p) seg += (R.base[p] * std::exp(ga * R.log_t[p] + gb * R.log_rest[p])) * R.L.row(p);
  };
  for (int i = 0; i <= n; ++i) {
    if (i == 0 && ga != 0) {
      sum(R.graded_a[0], R.graded_a[1]);
      // the last 2^-60 in closed form: omega ~ t^ga there, l_g and (1 - t)^gb constant to first order
      seg += (std::pow(R.eps_a, ga + 1) / (ga + 1)) * R.l_at_0;
    } else if (i == n && gb != 0) {
      sum(R.graded_b[0], R.graded_b[1]);
      seg += (std::pow(R.eps_b, gb + 1) / (gb + 1)) * R.l_at_1;
    } else {
      sum(R.plain[i], R.plain[i + 1]);
    }
    M.row(i) = i == 0 ? seg : Eigen::RowVectorXd(M.row(i - 1) + seg);
  }
  return M;
}

}  // namespace

Eigen::MatrixXd singular_integration(int per_piece, double ga, double gb) {
  return product_integration(product_rule(per_piece), ga, gb);
}

Eigen::VectorXcd integrate_along_boundary(const RefinedCage& rc, const BoundaryQuadrature& q, const Eigen::MatrixXd& W,
                                         const Eigen::VectorXcd& fprime, const Eigen::VectorXd& exponent) {
  const long r = rc.z.size(), per = W.rows(), k = q.w.size();
  std::vector<double> x, wt;
  gauss_legendre(static_cast<int>(per), x, wt);
  std::optional<ProductRule> rule;  // built at the first changed corner, shared by all pieces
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
      if (!rule) rule = product_rule(static_cast<int>(per));
      const Eigen::MatrixXd M = product_integration(*rule, ga, gb);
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
