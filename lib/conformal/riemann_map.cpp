#include "conformal/riemann_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "conformal/anchored_antiderivative.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/row_blocked_product.hpp"
#include "planar/cage.hpp"

namespace deform {
namespace {
using cd = std::complex<double>;

Eigen::VectorXcd raw_points(const RiemannSolution& sol, const Eigen::VectorXcd& points);

/// F = int exp(h) along the boundary from refined vertex 0 at the anchors (refined vertex j, then
/// piece j's samples, for every piece: r (per + 1) values), and the image's arc length int |exp(h)| ds
/// to each of them (a + 1 values, the last the whole loop's). Per piece the samples' own
/// Gauss-Legendre integration matrix, or product integration where a cage corner makes f' ~ r^gamma
/// (gamma = pi/alpha - 1, thesis 4.3.1). F's closure error (0 for exact quadrature of a holomorphic
/// function) is left in: F only measures how far the integrated derivative's boundary is from a circle.
struct BoundaryIntegrals {
  Eigen::VectorXcd points, F;
  Eigen::VectorXd arc;
};
BoundaryIntegrals integrate_to_anchors(const RefinedCage& rc, const BoundaryQuadrature& q, const Eigen::VectorXcd& fprime,
                                       const Eigen::VectorXd& gamma) {
  const long r = rc.z.size(), k = q.w.size(), per = k / r;
  const Eigen::MatrixXd W = gauss_integration(static_cast<int>(per));
  std::vector<double> x, wt;
  gauss_legendre(static_cast<int>(per), x, wt);
  BoundaryIntegrals out;
  out.F.resize(r * (per + 1));
  out.points.resize(r * (per + 1));
  out.arc.resize(r * (per + 1) + 1);
  cd start = 0;
  double run = 0;
  for (long j = 0; j < r; ++j) {
    const cd E = rc.z[(j + 1) % r] - rc.z[j];
    const double len = std::abs(E);
    const auto fp = fprime.segment(j * per, per);
    const long at = j * (per + 1);
    out.F[at] = start;
    out.arc[at] = run;
    out.points[at] = rc.z[j];
    for (long i = 0; i < per; ++i) out.points[at + 1 + i] = q.w[j * per + i];
    const double ga = gamma[j], gb = gamma[(j + 1) % r];
    cd total = 0;
    double total_arc = 0;
    if (ga != 0 || gb != 0) {
      const Eigen::MatrixXd M = singular_integration(static_cast<int>(per), ga, gb);
      Eigen::VectorXcd h(per);
      for (long g = 0; g < per; ++g) h[g] = fp[g] / (std::pow(x[g], ga) * std::pow(1 - x[g], gb));
      const Eigen::VectorXd habs = h.cwiseAbs();
      for (long i = 0; i < per; ++i) {
        out.F[at + 1 + i] = start + E * (M.row(i) * h)(0, 0);
        out.arc[at + 1 + i] = run + len * M.row(i).dot(habs);
      }
      total = (M.row(per) * h)(0, 0);
      total_arc = M.row(per).dot(habs);
    } else {
      for (long i = 0; i < per; ++i) {
        cd acc = 0;
        double acc_arc = 0;
        for (long g = 0; g < per; ++g) {
          acc += W(i, g) * fp[g];
          acc_arc += W(i, g) * std::abs(fp[g]);
        }
        out.F[at + 1 + i] = start + E * acc;
        out.arc[at + 1 + i] = run + len * acc_arc;
        total += wt[i] * fp[i];
        total_arc += wt[i] * std::abs(fp[i]);
      }
    }
    start += E * total;
    run += len * total_arc;
  }
  out.arc[out.arc.size() - 1] = run;
  // an interpolant of |f'| > 0 may dip between samples where |f'| changes by orders of magnitude
  // within a piece: the anchors' order along the circle must be their order along the boundary
  for (long i = 1; i < out.arc.size(); ++i) out.arc[i] = std::max(out.arc[i], out.arc[i - 1]);
  return out;
}

/// Step 1 of eq. 4.9: the harmonic g with Re g = u = -log|w - z0| on the boundary (no singular
/// vertices); v = Im g gives arg f(w) = arg(w - z0) + v(w).
BoundarySystem solve_log_modulus(const Cage& cage, cd centre, const RefineOptions& opt) {
  return build_boundary_system(cage, Eigen::VectorXi(), opt, [&](const RefinedCage&, const BoundaryQuadrature& q) {
    Eigen::MatrixXd u(q.w.size(), 1);
    for (long i = 0; i < q.w.size(); ++i) u(i, 0) = -std::log(std::abs(q.w[i] - centre));
    return u;
  });
}

/// The angle of every cage edge's tangent, unwrapped along the boundary from edge 0's: edge e's is
/// edge e - 1's plus the turning angle at vertex e.
Eigen::VectorXd edge_tangents(const Cage& cage) {
  const long n = cage.z.size();
  Eigen::VectorXd tangent(n);
  tangent[0] = std::arg(cage.z[1] - cage.z[0]);
  for (long e = 1; e < n; ++e) tangent[e] = tangent[e - 1] + turning_angle(cage.z, e);
  return tangent;
}

/// Step 2: arg f'(w) = arg f(w) + pi/2 - arg T(w), unwrapped along the boundary: the winding of
/// arg(w - z0) and of the tangent's angle cancel over the loop, leaving jumps alpha - pi at the
/// corners, so every cage vertex is singular. b1 and g are step 1's system and solution.
BoundarySystem solve_derivative_argument(const Cage& cage, cd centre, const RefineOptions& opt, const BoundarySystem& b1,
                                         const Eigen::VectorXcd& g) {
  const long n = cage.z.size();
  const Eigen::VectorXd tangent = edge_tangents(cage);
  Eigen::VectorXi every(n);
  for (long e = 0; e < n; ++e) every[e] = static_cast<int>(e);
  return build_boundary_system(cage, every, opt, [&](const RefinedCage& rc, const BoundaryQuadrature& q) {
    const Eigen::VectorXd v = (generalized_cauchy(b1.refined, q.w) * g).imag();
    Eigen::MatrixXd theta(q.w.size(), 1);
    double around = 0;
    for (long i = 0; i < q.w.size(); ++i) {
      around = i == 0 ? std::arg(q.w[0] - centre) : around + std::arg((q.w[i] - centre) / (q.w[i - 1] - centre));
      theta(i, 0) = around + v[i] + kPi / 2 - tangent[rc.edge[q.piece[i]]];
    }
    return theta;
  });
}

/// eq. 4.9 direct: Im g(z0) = 0 makes f_direct'(z0) = exp(u(z0)) real positive, as the automorphism
/// makes f_log's; eps, its boundary error, bounds its interior error (maximum principle).
void set_direct_map(RiemannSolution& sol, const BoundarySystem& b1, const Eigen::VectorXcd& g, const Eigen::VectorXcd& c1) {
  sol.direct_coefficients = g;
  sol.direct_coefficients.array() -= cd(0, (generalized_cauchy(b1.refined, c1) * g)[0].imag());
  sol.direct_error = ((b1.coords * g).real() - b1.data.col(0)).cwiseAbs().maxCoeff();
  sol.direct_refined = b1.refined;
}

/// The exponent gamma = pi / alpha - 1 of f' ~ r^gamma at every refined vertex that is a cage corner
/// of interior angle alpha (thesis 4.3.1); 0 elsewhere and at straight vertices.
Eigen::VectorXd corner_gamma(const Cage& cage, const RefinedCage& rc) {
  Eigen::VectorXd gamma = Eigen::VectorXd::Zero(rc.z.size());
  for (long i = 0; i < rc.vertex_of.size(); ++i) {
    const double a = interior_angle(cage.z, rc.singular[i]);
    if (std::abs(a - kPi) > 1e-12) gamma[rc.vertex_of[i]] = kPi / a - 1;
  }
  return gamma;
}

/// The angle's origin phi0 of the anchors on the circle: it aligns the circle's tangent i e^{i phi}
/// with the direction of f' T at the samples (their circular mean, weighted by image arc length).
/// hs = h at the samples, scaled so that the loop's image length is 2 pi; L the unscaled length.
double anchor_origin(const RefinedCage& rc, const BoundaryQuadrature& samples, const Eigen::VectorXcd& hs,
                     const BoundaryIntegrals& bi, double L) {
  const long na = bi.F.size();
  const long per = samples.w.size() / rc.z.size();
  cd mean = 0;
  for (long i = 0; i < na; ++i) {
    if (i % (per + 1) == 0) continue;  // vertices: f' has no direction at a corner
    const long l = (i / (per + 1)) * per + (i % (per + 1)) - 1;
    const cd T = rc.z[(samples.piece[l] + 1) % rc.z.size()] - rc.z[samples.piece[l]];
    const double dir = hs[l].imag() + std::arg(T);
    mean += (bi.arc[i + 1] - bi.arc[i]) * std::polar(1.0, dir - kPi / 2 - 2 * kPi * bi.arc[i] / L);
  }
  return std::arg(mean);
}

/// The anchors' images: on the unit circle at phi0 plus 2 pi times their image arc length over L.
void place_anchors(RiemannSolution& sol, const BoundaryIntegrals& bi, double phi0, double L) {
  const long na = bi.F.size();
  sol.anchor_points = bi.points;
  sol.anchor_angles.resize(na);
  sol.anchor_values.resize(na);
  for (long i = 0; i < na; ++i) {
    sol.anchor_angles[i] = phi0 + 2 * kPi * bi.arc[i] / L;
    sol.anchor_values[i] = std::polar(1.0, sol.anchor_angles[i]);
  }
}

/// The integrated derivative's boundary F, translated onto the anchors (least squares, weighted by
/// image arc length) and taken through the automorphism: its largest distance from the circle.
double boundary_modulus_error(const RiemannSolution& sol, const BoundaryIntegrals& bi, double L) {
  const long na = bi.F.size();
  const cd w0 = sol.mobius_centre;
  cd shift = 0;
  double total = 0;
  for (long i = 0; i < na; ++i) {
    const double len = bi.arc[i + 1] - bi.arc[i];
    shift += len * (sol.anchor_values[i] - 2 * kPi / L * bi.F[i]);
    total += len;
  }
  shift /= total;
  double off = 0;
  for (long i = 0; i < na; ++i) {
    const cd w = 2 * kPi / L * bi.F[i] + shift;
    off = std::max(off, std::abs(std::abs(sol.mobius_rotation * (w - w0) / (1.0 - std::conj(w0) * w)) - 1));
  }
  return off;
}

}  // namespace

RiemannSolution solve_riemann(const Cage& cage, std::complex<double> centre, const RefineOptions& opt) {
  if (!strictly_inside(cage, centre)) {
    std::ostringstream m;
    m.precision(10);
    m << "the Riemann map's centre (" << centre.real() << ", " << centre.imag() << ") is not strictly inside the cage";
    throw InternalError("solve_riemann", m.str());
  }
  Eigen::VectorXcd c1(1);
  c1[0] = centre;
  const BoundarySystem b1 = solve_log_modulus(cage, centre, opt);
  const Eigen::VectorXcd g = b1.solution.col(0);
  BoundarySystem b2 = solve_derivative_argument(cage, centre, opt, b1, g);

  RiemannSolution sol;
  sol.cage = cage;
  sol.centre = centre;
  sol.report = b1.report;
  set_direct_map(sol, b1, g, c1);
  sol.derivative_report = b2.report;
  sol.refined = std::move(b2.refined);
  const RefinedCage& rc = sol.refined;
  // h = i H(arg f'): Im h = Re H = the data (as g = i H(theta) of the conformal method, 4.8)
  Eigen::VectorXcd h = cd(0, 1) * b2.solution.col(0);
  Eigen::VectorXcd hs = b2.coords * h;
  h.array() -= hs.real().maxCoeff();  // sum_c C_c = 1: no overflow in exp at the samples
  hs.array() -= hs.real().maxCoeff();

  // 3. the boundary's images: on the unit circle at the angle of their image arc length from vertex 0
  // (relative accuracy: |f'| = exp(Re h)), exp(h) scaled so that the loop's is 2 pi. A boundary
  // point's image taken from the integral of f' instead (F, the integrated derivative's boundary) is
  // off the circle by the fits' error (1e-4..1e-3 on the horse): at a convex hoof corner, where the
  // three images of a triangle with all vertices on the boundary are ~1e-7 apart and their exact
  // triangle is a sliver of relative area 1e-8, the off-circle error made it fold.
  const BoundaryIntegrals bi = integrate_to_anchors(rc, b2.samples, hs.array().exp(), corner_gamma(cage, rc));
  const double L = bi.arc[bi.F.size()];
  if (!(L > 0) || !std::isfinite(L)) throw RuntimeFailure("Riemann map: the boundary's image has no length");
  const double log_scale = std::log(2 * kPi / L);
  h.array() += log_scale;
  hs.array() += log_scale;
  place_anchors(sol, bi, anchor_origin(rc, b2.samples, hs, bi, L), L);

  // 4. f(z0) = 0 and f'(z0) > 0 by the disk automorphism m(w) = rot (w - w0) / (1 - conj(w0) w),
  // w0 the image of the centre: it keeps the circle and is a near-similarity at the scale of a
  // crowded region's images (its second derivative is O(1))
  sol.coefficients = h;
  sol.mobius_centre = 0;
  sol.mobius_rotation = 1;
  const cd w0 = raw_points(sol, c1)[0];
  const cd hc = (generalized_cauchy(rc, c1) * h)[0];
  // d/dz of m(raw(z)) at z0 = rot exp(h(z0)) / (1 - |w0|^2)
  sol.mobius_centre = w0;
  sol.mobius_rotation = std::polar(1.0, -hc.imag());
  sol.boundary_modulus_error = boundary_modulus_error(sol, bi, L);
  if (!sol.coefficients.allFinite() || !sol.anchor_values.allFinite() || !sol.direct_coefficients.allFinite() ||
      !std::isfinite(sol.direct_error) || !std::isfinite(std::abs(w0)) || !(std::abs(w0) < 1))
    throw RuntimeFailure("Riemann map: the solution is not finite, or the centre's image is off the disk");
  return sol;
}

namespace {

/// The raw map (before the automorphism) at the points: a point on the boundary on the unit circle
/// at its image arc length from the nearest anchor of its piece (so that the images of boundary
/// points stay on the circle in their order: a triangle with three boundary vertices at a crowded
/// convex corner has an exact image of relative area ~1e-8, which any off-circle error folds),
/// every other point from the nearest anchor it sees (anchored_antiderivative).
Eigen::VectorXcd raw_points(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  const RefinedCage& rc = sol.refined;
  const long r = rc.z.size(), m = points.size();
  const long per = sol.anchor_points.size() / r - 1;
  const double eps = 1e-12 * rc.scale;
  Eigen::VectorXcd raw(m);
  std::vector<long> inner;
  for (long i = 0; i < m; ++i) {
    const cd z = points[i];
    long piece = -1;
    for (long j = 0; j < r && piece < 0; ++j) {
      const cd a = rc.z[j], E = rc.z[(j + 1) % r] - a;
      const double t = std::real((z - a) / E);
      if (t >= 0 && t <= 1 && std::abs(z - (a + t * E)) <= eps) piece = j;
    }
    if (piece < 0) {
      inner.push_back(i);
      continue;
    }
    // the piece's anchors: its start vertex, its samples, its end vertex (the next piece's start,
    // one turn on for the last piece)
    long best = -1;
    double best_d = 1e300, best_angle = 0;
    for (long g = 0; g <= per + 1; ++g) {
      const long at = piece * (per + 1) + g;
      const bool end = g == per + 1;
      const long idx = end ? ((piece + 1) % r) * (per + 1) : at;
      const double d = std::abs(z - sol.anchor_points[idx]);
      if (d < best_d) {
        best_d = d;
        best = idx;
        best_angle = sol.anchor_angles[idx] + (end && piece + 1 == r ? 2 * kPi : 0);
      }
    }
    const cd w = sol.anchor_points[best];
    const cd E = rc.z[(piece + 1) % r] - rc.z[piece];
    const double along = std::real(std::conj(E) * (z - w));  // > 0: z after the anchor
    const double arc = integrate_exp_segment(rc, sol.coefficients, w, z, true).real();
    raw[i] = std::polar(1.0, best_angle + (along >= 0 ? arc : -arc));
  }
  if (!inner.empty()) {
    Eigen::VectorXcd zi(static_cast<long>(inner.size()));
    for (size_t q = 0; q < inner.size(); ++q) zi[static_cast<long>(q)] = points[inner[q]];
    // inside, only the middle sample of every piece anchors: exp(h) has weak (r log r) singularities
    // at every refined vertex, and a segment from an anchor next to one needs ~10 bisections toward it
    Eigen::VectorXcd ap(r), av(r);
    for (long j = 0; j < r; ++j) {
      ap[j] = sol.anchor_points[j * (per + 1) + 1 + per / 2];
      av[j] = sol.anchor_values[j * (per + 1) + 1 + per / 2];
    }
    const Eigen::VectorXcd fi = anchored_antiderivative(sol.cage, rc, sol.coefficients, ap, av, zi);
    for (size_t q = 0; q < inner.size(); ++q) raw[inner[q]] = fi[static_cast<long>(q)];
  }
  return raw;
}

}  // namespace

namespace {

/// f_direct = (z - z0) exp(g) (eq. 4.9) and the blend weight w at the points (the rule: riemann_map.hpp)
void direct_and_weight(const RiemannSolution& sol, const Eigen::VectorXcd& points, Eigen::VectorXcd& direct,
                       Eigen::VectorXd& weight) {
  const long m = points.size();
  // in fixed row blocks: a point's value does not depend on which points are evaluated with it
  const Eigen::VectorXcd g =
      row_blocked_product(generalized_cauchy(sol.direct_refined, points), Eigen::MatrixXcd(sol.direct_coefficients)).col(0);
  const Eigen::VectorXcd h =
      row_blocked_product(generalized_cauchy(sol.refined, points), Eigen::MatrixXcd(sol.coefficients)).col(0);
  direct = (points.array() - sol.centre) * g.array().exp();
  const cd w0 = sol.mobius_centre, rot = sol.mobius_rotation;
  const double E = std::max(sol.direct_error, sol.boundary_modulus_error);
  const double lo = std::log(30.0), hi = std::log(3000.0);
  weight.resize(m);
  for (long i = 0; i < m; ++i) {
    const double d = boundary_distance(sol.cage, points[i]);
    // |f'| = |exp(h)| |1 + conj(w0) f / rot|^2 / (1 - |w0|^2) (the automorphism's derivative at the
    // raw image, here from f_direct: an approximate factor is enough for the indicator)
    const double fprime = std::exp(h[i].real()) * std::norm(1.0 + std::conj(w0) * direct[i] / rot) / (1 - std::norm(w0));
    const double q = std::log(fprime * d / E);
    // q = -inf on the boundary (d = 0): w = 0; +inf (E = 0 inside): w = 1; NaN: w = 0
    double x = std::isnan(q) ? 0.0 : std::clamp((q - lo) / (hi - lo), 0.0, 1.0);
    if (!std::isfinite(direct[i].real()) || !std::isfinite(direct[i].imag())) x = 0;
    weight[i] = x * x * (3 - 2 * x);
  }
}

}  // namespace

Eigen::VectorXd riemann_blend_weight(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  Eigen::VectorXcd direct;
  Eigen::VectorXd w;
  direct_and_weight(sol, points, direct, w);
  return w;
}

Eigen::VectorXcd riemann_points_log_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  const Eigen::VectorXcd raw = raw_points(sol, points);
  const cd w0 = sol.mobius_centre;
  return sol.mobius_rotation * (raw.array() - w0) / (1.0 - std::conj(w0) * raw.array());
}

Eigen::VectorXcd riemann_points(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  // reject points outside the cage the way f_log does, also where f_log is not needed
  const auto inside = inside_cage(sol.cage, points);
  for (long i = 0; i < points.size(); ++i)
    if (!inside[i] || !std::isfinite(points[i].real()) || !std::isfinite(points[i].imag()))
      refuse_cage_point(i, points[i], "lies outside the cage");
  if (sol.formula == RiemannFormula::log_derivative) return riemann_points_log_derivative(sol, points);
  Eigen::VectorXcd f;
  Eigen::VectorXd w;
  direct_and_weight(sol, points, f, w);
  // eq. 4.9 alone (the thesis's formula): f_direct = (z - z0) exp(g) at every point
  if (sol.formula == RiemannFormula::direct) return f;
  std::vector<long> need;
  for (long i = 0; i < f.size(); ++i)
    if (w[i] < 1) need.push_back(i);
  if (need.empty()) return f;
  Eigen::VectorXcd zs(static_cast<long>(need.size()));
  for (size_t q = 0; q < need.size(); ++q) zs[static_cast<long>(q)] = points[need[q]];
  const Eigen::VectorXcd fl = riemann_points_log_derivative(sol, zs);
  for (size_t q = 0; q < need.size(); ++q) {
    const long i = need[q];
    f[i] = w[i] * f[i] + (1 - w[i]) * fl[static_cast<long>(q)];
  }
  return f;
}

Eigen::VectorXcd riemann_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  // d m(raw)/dz = rot (1 - |w0|^2) / (1 - conj(w0) raw)^2 exp(h)
  const Eigen::VectorXcd raw = raw_points(sol, points);
  const Eigen::VectorXcd h =
      row_blocked_product(generalized_cauchy(sol.refined, points), Eigen::MatrixXcd(sol.coefficients)).col(0);
  const cd w0 = sol.mobius_centre;
  Eigen::VectorXcd out(points.size());
  for (long i = 0; i < points.size(); ++i) {
    const cd den = 1.0 - std::conj(w0) * raw[i];
    out[i] = sol.mobius_rotation * (1 - std::norm(w0)) / (den * den) * std::exp(h[i]);
  }
  return out;
}

Eigen::VectorXd riemann_derivative_modulus(const RiemannSolution& sol, const Eigen::VectorXcd& points) {
  // |d m(raw)/dz| = |exp(h)| (1 - |w0|^2) / |1 - conj(w0) raw|^2
  const Eigen::VectorXcd raw = raw_points(sol, points);
  const Eigen::VectorXd h = (generalized_cauchy(sol.refined, points) * sol.coefficients).real();
  const cd w0 = sol.mobius_centre;
  Eigen::VectorXd out(points.size());
  for (long i = 0; i < points.size(); ++i) out[i] = std::exp(h[i]) * (1 - std::norm(w0)) / std::norm(1.0 - std::conj(w0) * raw[i]);
  return out;
}

}  // namespace deform
