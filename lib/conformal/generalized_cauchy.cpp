#include "conformal/generalized_cauchy.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/constants.hpp"
#include "planar/coordinate_rows.hpp"

namespace deform {
namespace {

using cd = std::complex<double>;

/// Far from a piece (|tau| > 8) the closed forms L(tau) lambda + poly(tau) cancel to O(1/tau) from
/// terms of size tau^2 (graded pieces near a corner are 1e-5 of the distance to most points): there
/// the Laurent series of the integral is used instead, int_0^1 L(t)/(t - tau) dt = -sum_n M_n tau^-(n+1)
/// with the moments M_n = int_0^1 L(t) t^n dt; 18 terms reach 8^-19 = 7e-18.
constexpr int kSeriesTerms = 18;
constexpr double kSeriesRadius2 = 64;
struct Moments {
  double m0[kSeriesTerms], mc[kSeriesTerms], m1[kSeriesTerms];
  Moments() {
    for (int n = 0; n < kSeriesTerms; ++n) {
      m0[n] = 2.0 / (n + 3) - 3.0 / (n + 2) + 1.0 / (n + 1);  // L0 = 2t^2 - 3t + 1
      mc[n] = 4.0 / (n + 2) - 4.0 / (n + 3);                  // Lc = 4t - 4t^2
      m1[n] = 2.0 / (n + 3) - 1.0 / (n + 2);                  // L1 = 2t^2 - t
    }
  }
};
const Moments kMoments;

struct PieceData {
  Eigen::VectorXcd E, invE;  // E[j] = z_{j+1} - z_j
  Eigen::VectorXd lenE;
};

/// Interior angle at refined vertex v (in (0, 2 pi)) and the unit inward bisector.
void corner(const Eigen::VectorXcd& z, const PieceData& pd, long v, double& alpha, cd& bisector) {
  const long r = z.size();
  const cd out = pd.E[v] / pd.lenE[v];
  const long p = (v + r - 1) % r;
  const cd back = -pd.E[p] / pd.lenE[p];
  alpha = std::arg(back / out);  // from the outgoing to the incoming edge, counter-clockwise
  if (alpha <= 0) alpha += 2 * kPi;
  bisector = out * std::polar(1.0, 0.5 * alpha);
}

/// B_j = z_j - z and lb_j = ln|B_j|^2 for every refined vertex; returns the first vertex within tol
/// of z, or -1.
long vertex_offsets(const RefinedCage& rc, double tol, cd z, std::vector<cd>& B, std::vector<double>& lb) {
  const long r = rc.z.size();
  long vertex = -1;
  for (long j = 0; j < r; ++j) {
    B[j] = rc.z[j] - z;
    const double nb = std::norm(B[j]);
    if (vertex < 0 && nb <= tol * tol) vertex = j;
    lb[j] = std::log(nb);
  }
  return vertex;
}

/// A point at refined vertex v where the coordinates have no limit (a derivative, or a singular
/// vertex): moved just inside along the bisector (a triangulation of the cage has its vertices as
/// points), B and lb recomputed there. Returns the vertex the moved point is still at, or -1.
long move_off_vertex(const RefinedCage& rc, const PieceData& pd, double tol, int order, long v, cd& z,
                     std::vector<cd>& B, std::vector<double>& lb) {
  const long r = rc.z.size();
  double alpha;
  cd bis;
  corner(rc.z, pd, v, alpha, bis);
  // 1e-8 of a piece for values (the map's displacement there is |f'| times that); 1e-6 for
  // derivatives, whose 1/B terms cancel between the two pieces and would lose digits closer in
  z = rc.z[v] + std::max((order > 0 ? 1e-6 : 1e-8) * std::min(pd.lenE[v], pd.lenE[(v + r - 1) % r]), 10 * tol) * bis;
  return vertex_offsets(rc, tol, z, B, lb);
}

/// Piece j's three terms far from it (|tau|^2 > kSeriesRadius2), by the Laurent series in u = 1/tau.
void add_series_terms(const PieceData& pd, long j, cd tau, int order, long c0, long cc, long c1, cd* row) {
  // Horner in u = 1/tau: J = -sum M_n u^(n+1); dJ/dtau = sum (n+1) M_n u^(n+2)
  // u = 1/tau = conj(tau)/|tau|^2, and Horner in real arithmetic (std::complex products and
  // quotients go through NaN-checking library calls; this loop is most of the precompute)
  const double n2 = std::norm(tau), ur = tau.real() / n2, ui = -tau.imag() / n2;
  // terms for |u|^(N+1) < 1e-17: (N+1) ln|tau| > 39.1; 18 at |tau| = 8, 8 at 100 (most pieces)
  const int terms = n2 > 1e6 ? 6 : n2 > 1e4 ? 9 : n2 > 1e3 ? 12 : n2 > 256 ? 14 : kSeriesTerms;
  double a0r = 0, a0i = 0, acr = 0, aci = 0, a1r = 0, a1i = 0;
  const bool deriv = order != 0;
  for (int q = terms - 1; q >= 0; --q) {
    const double w = deriv ? q + 1.0 : 1.0;
    double tr = a0r * ur - a0i * ui + w * kMoments.m0[q];
    a0i = a0r * ui + a0i * ur;
    a0r = tr;
    tr = acr * ur - aci * ui + w * kMoments.mc[q];
    aci = acr * ui + aci * ur;
    acr = tr;
    tr = a1r * ur - a1i * ui + w * kMoments.m1[q];
    a1i = a1r * ui + a1i * ur;
    a1r = tr;
  }
  // order 0: J = -a u; order 1: dJ/dz = a u^2 / E
  cd f = deriv ? cd(ur * ur - ui * ui, 2 * ur * ui) * pd.invE[j] : cd(-ur, -ui);
  const double fr = f.real(), fi = f.imag();
  row[c0] += cd(a0r * fr - a0i * fi, a0r * fi + a0i * fr);
  row[cc] += cd(acr * fr - aci * fi, acr * fi + aci * fr);
  row[c1] += cd(a1r * fr - a1i * fi, a1r * fi + a1i * fr);
}

/// Piece j's three terms near it, in closed form from lambda = log(B_k / B_j) (with the piece's
/// angle as its imaginary part).
void add_closed_form_terms(const PieceData& pd, long j, long k, cd tau, cd lam, int order, const std::vector<cd>& B,
                           long c0, long cc, long c1, cd* row) {
  if (order == 0) {
    // Lagrange basis on the piece: L0 = (1-t)(1-2t), Lc = 4t(1-t), L1 = t(2t-1); the integral of
    // L(t)/(t - tau) over (0, 1) is L(tau) lambda + the integral of the polynomial quotient
    row[c0] += (1.0 - tau) * (1.0 - 2.0 * tau) * lam + 2.0 * tau - 2.0;
    row[cc] += 4.0 * tau * (1.0 - tau) * lam + 2.0 - 4.0 * tau;
    row[c1] += tau * (2.0 * tau - 1.0) * lam + 2.0 * tau;
  } else {
    // d/dz = (1/E) d/dtau, dlambda/dtau = 1/(tau (tau - 1)); 1/tau = -E/B_j, 1/(tau - 1) = -E/B_k
    const cd iE = pd.invE[j];
    row[c0] += iE * ((4.0 * tau - 3.0) * lam + 4.0) + 1.0 / B[j];
    row[cc] += iE * ((4.0 - 8.0 * tau) * lam - 8.0);
    row[c1] += iE * ((4.0 * tau - 1.0) * lam + 4.0) - 1.0 / B[k];
  }
}

/// The sum over the pieces of one row (before the 1 / (2 pi i) factor), for a point at no refined
/// vertex but v (-1: none). Returns the winding: the sum of the angles the pieces subtend.
double add_piece_terms(const RefinedCage& rc, const PieceData& pd, double tol, int order, long v,
                       const std::vector<cd>& B, const std::vector<double>& lb, cd* row) {
  const long r = rc.z.size();
  double winding = 0;
  for (long j = 0; j < r; ++j) {
    const long k = (j + 1) % r;
    const long c0 = rc.cv_plus[j], cc = rc.ce[j], c1 = rc.cv_minus[k];
    if (j == v || k == v) {
      // the piece touches the vertex z is at: tau = 0 (j == v) or 1 (k == v); the L(tau) lambda terms
      // with L = 0 there vanish (tau log tau -> 0), the one with L = 1 is combined below
      if (j == v) {
        row[c0] += -2.0;
        row[cc] += 2.0;
      } else {
        row[cc] += -2.0;
        row[c1] += 2.0;
      }
      continue;
    }
    // angle the piece subtends, interior-side limit on the piece itself (see planar/cauchy_green.cpp)
    const cd P = std::conj(B[j]) * B[k];
    double angle = std::atan2(P.imag(), P.real());
    if (angle < 0 && P.real() < 0 && std::abs((std::conj(B[j]) * pd.E[j]).imag()) <= tol * pd.lenE[j])
      angle += 2 * kPi;
    winding += angle;
    const cd tau = -B[j] * pd.invE[j];
    if (std::norm(tau) > kSeriesRadius2)
      add_series_terms(pd, j, tau, order, c0, cc, c1, row);
    else
      add_closed_form_terms(pd, j, k, tau, cd(0.5 * (lb[k] - lb[j]), angle), order, B, c0, cc, c1, row);
  }
  return winding;
}

/// One row (order 0: coordinates, 1: derivatives) at point z, written to `row` (s contiguous values).
void gc_row(const RefinedCage& rc, const PieceData& pd, double tol, int order, long index, cd z,
            std::vector<cd>& B, std::vector<double>& lb, cd* row) {
  const long r = rc.z.size(), s = rc.functions;
  long v = vertex_offsets(rc, tol, z, B, lb);
  if (v >= 0 && (order > 0 || rc.is_singular(static_cast<int>(v)))) {
    v = move_off_vertex(rc, pd, tol, order, v, z, B, lb);
    if (v >= 0) refuse_cage_point(index, z, "cannot be moved off a singular cage vertex");
  }
  for (long c = 0; c < s; ++c) row[c] = 0;
  const double winding = add_piece_terms(rc, pd, tol, order, v, B, lb, row);
  if (v >= 0) {
    // regular vertex (order 0 only): the two adjacent logs combine into the angle the two pieces
    // subtend from inside, 2 pi - interior angle (Appendix F, CV_j(z_j))
    double alpha;
    cd bis;
    corner(rc.z, pd, v, alpha, bis);
    const long p = (v + r - 1) % r;
    row[rc.cv_minus[v]] += cd(std::log(pd.lenE[v] / pd.lenE[p]), 2 * kPi - alpha);
  } else if (winding < kPi) {
    refuse_cage_point(index, z, "lies outside the cage; generalized Cauchy coordinates are defined inside it and on it");
  }
  const cd inv2pii = 1.0 / cd(0, 2 * kPi);
  for (long c = 0; c < s; ++c) row[c] *= inv2pii;
}

Eigen::MatrixXcd evaluate(const RefinedCage& rc, const Eigen::VectorXcd& points, int order) {
  const long r = rc.z.size(), m = points.size(), s = rc.functions;
  PieceData pd;
  pd.E.resize(r);
  for (long j = 0; j < r; ++j) pd.E[j] = rc.z[(j + 1) % r] - rc.z[j];
  pd.invE = pd.E.cwiseInverse();
  pd.lenE = pd.E.cwiseAbs();
  const double tol = 1e-12 * rc.scale;
  // one row of column-major K spans s cache lines: rows in groups (coordinate_rows)
  return coordinate_rows(m, s, r, 2, [&](long i, std::vector<cd>& B, std::vector<double>& lb, cd* row) {
    gc_row(rc, pd, tol, order, i, points[i], B, lb, row);
  });
}

}  // namespace

Eigen::MatrixXcd generalized_cauchy(const RefinedCage& rc, const Eigen::VectorXcd& points) {
  return evaluate(rc, points, 0);
}
Eigen::MatrixXcd generalized_cauchy_d1(const RefinedCage& rc, const Eigen::VectorXcd& points) {
  return evaluate(rc, points, 1);
}

}  // namespace deform
