#include "conformal/riemann_inverse.hpp"

#include <algorithm>
#include <cmath>

#include "conformal/generalized_cauchy.hpp"
#include "core/constants.hpp"
#include "core/row_blocked_product.hpp"
#include "core/error.hpp"
#include "planar/triangulate_cage.hpp"

namespace deform {
namespace {
using cd = std::complex<double>;

int cell_of(double x, int grid) { return std::clamp(static_cast<int>((x + 1) * 0.5 * grid), 0, grid - 1); }

/// Barycentric coordinates of w in the image triangle t (its smallest one: >= 0 inside).
Eigen::Vector3d barycentric(const RiemannInverseTable& tb, int t, cd w) {
  const cd a = tb.f[tb.F(t, 0)], b = tb.f[tb.F(t, 1)], c = tb.f[tb.F(t, 2)];
  const double det = std::imag(std::conj(b - a) * (c - a));
  Eigen::Vector3d l;
  l[1] = std::imag(std::conj(w - a) * (c - a)) / det;
  l[2] = std::imag(std::conj(b - a) * (w - a)) / det;
  l[0] = 1 - l[1] - l[2];
  return l;
}

/// The start: the triangle (of the cells nearest w that hold any) whose smallest barycentric
/// coordinate of w is largest, interpolated with the coordinates clamped to the triangle (a point
/// between an image chord and the circle starts on the chord's triangle).
cd start_point(const RiemannInverseTable& tb, cd w) {
  const int cx = cell_of(w.real(), tb.grid), cy = cell_of(w.imag(), tb.grid);
  for (int ring = 0; ring < tb.grid; ++ring) {
    int best = -1;
    double best_min = -1e300;
    Eigen::Vector3d best_l;
    for (int y = std::max(0, cy - ring); y <= std::min(tb.grid - 1, cy + ring); ++y)
      for (int x = std::max(0, cx - ring); x <= std::min(tb.grid - 1, cx + ring); ++x)
        for (int t : tb.cells[static_cast<size_t>(y * tb.grid + x)]) {
          const Eigen::Vector3d l = barycentric(tb, t, w);
          if (l.minCoeff() > best_min) {
            best_min = l.minCoeff();
            best = t;
            best_l = l;
          }
        }
    if (best < 0) continue;
    best_l = best_l.cwiseMax(0.0);
    best_l /= best_l.sum();
    return best_l[0] * tb.z[tb.F(best, 0)] + best_l[1] * tb.z[tb.F(best, 1)] + best_l[2] * tb.z[tb.F(best, 2)];
  }
  throw InternalError("riemann_inverse", "the starting table holds no triangle");
}

/// raw = the automorphism's inverse of f: the angle the anchors' angles are measured in.
cd raw_of(const RiemannSolution& sol, cd w) {
  const cd u = w / sol.mobius_rotation;
  return (u + sol.mobius_centre) / (1.0 + std::conj(sol.mobius_centre) * u);
}

/// Points on the circle: bisection along the boundary between the anchors bracketing arg raw(w).
void invert_on_boundary(const RiemannSolution& sol, const Eigen::VectorXcd& w, const std::vector<long>& idx,
                        Eigen::VectorXcd& out) {
  if (idx.empty()) return;
  const Eigen::VectorXd& ang = sol.anchor_angles;
  const long a = ang.size();
  const long m = static_cast<long>(idx.size());
  Eigen::VectorXcd lo(m), hi(m);
  Eigen::VectorXcd target(m);
  for (long q = 0; q < m; ++q) {
    const double phi = std::arg(raw_of(sol, w[idx[static_cast<size_t>(q)]]));
    double t = ang[0] + std::fmod(std::fmod(phi - ang[0], 2 * kPi) + 2 * kPi, 2 * kPi);
    long i = static_cast<long>(std::upper_bound(ang.data(), ang.data() + a, t) - ang.data()) - 1;
    i = std::clamp(i, 0L, a - 1);
    lo[q] = sol.anchor_points[i];
    hi[q] = sol.anchor_points[(i + 1) % a];
    target[q] = std::polar(1.0, t);
  }
  // the image angle F(t) - arg target, relative to lo's image, grows along the piece from lo (t = 0,
  // F = -dt <= 0) to hi (t = 1): regula falsi with the Illinois halving (superlinear, and safe at a
  // convex corner where F ~ t^2), ~10 evaluations against bisection's 50
  RiemannSolution log_only = sol;
  log_only.formula = RiemannFormula::log_derivative;
  Eigen::VectorXcd rlo = riemann_points(log_only, lo);
  const Eigen::VectorXcd fhi = riemann_points(log_only, hi);
  Eigen::VectorXd ta = Eigen::VectorXd::Zero(m), tb = Eigen::VectorXd::Ones(m), Fa(m), Fb(m), dt(m);
  for (long q = 0; q < m; ++q) {
    rlo[q] = raw_of(sol, rlo[q]);
    dt[q] = std::arg(target[q] / rlo[q]);
    Fa[q] = -dt[q];
    Fb[q] = std::arg(raw_of(sol, fhi[q]) / rlo[q]) - dt[q];
  }
  std::vector<long> active;
  for (long q = 0; q < m; ++q)
    if (Fa[q] < 0 && Fb[q] > 0) active.push_back(q);
  std::vector<int> side(static_cast<size_t>(m), 0);
  for (int it = 0; it < 100 && !active.empty(); ++it) {
    const long na = static_cast<long>(active.size());
    Eigen::VectorXd t(na);
    Eigen::VectorXcd p(na);
    for (long i = 0; i < na; ++i) {
      const long q = active[static_cast<size_t>(i)];
      t[i] = (ta[q] * Fb[q] - tb[q] * Fa[q]) / (Fb[q] - Fa[q]);
      if (!(t[i] > ta[q] && t[i] < tb[q])) t[i] = 0.5 * (ta[q] + tb[q]);
      p[i] = lo[q] + t[i] * (hi[q] - lo[q]);
    }
    const Eigen::VectorXcd fp = riemann_points(log_only, p);
    std::vector<long> still;
    for (long i = 0; i < na; ++i) {
      const long q = active[static_cast<size_t>(i)];
      const double F = std::arg(raw_of(sol, fp[i]) / rlo[q]) - dt[q];
      if (F == 0) {
        ta[q] = tb[q] = t[i];
        continue;
      }
      // Illinois: the end kept twice in a row has its value halved
      if (F < 0) {
        ta[q] = t[i], Fa[q] = F;
        if (side[static_cast<size_t>(q)] < 0) Fb[q] *= 0.5;
        side[static_cast<size_t>(q)] = -1;
      } else {
        tb[q] = t[i], Fb[q] = F;
        if (side[static_cast<size_t>(q)] > 0) Fa[q] *= 0.5;
        side[static_cast<size_t>(q)] = 1;
      }
      if ((tb[q] - ta[q]) * std::abs(hi[q] - lo[q]) > 1e-15 * sol.refined.scale) still.push_back(q);
    }
    active.swap(still);
  }
  for (long q = 0; q < m; ++q) {
    // an exact anchor (F = 0 at an end) or the bracket's end nearer the root
    const double t = Fa[q] >= 0 ? ta[q] : Fb[q] <= 0 ? tb[q] : (-Fa[q] < Fb[q] ? ta[q] : tb[q]);
    out[idx[static_cast<size_t>(q)]] = lo[q] + t * (hi[q] - lo[q]);
  }
}

}  // namespace

void normalise_riemann(RiemannSolution& sol, std::complex<double> b) {
  Eigen::VectorXcd pb(1);
  pb[0] = b;
  // on the boundary riemann_points is the log derivative's value, on the circle (w = 0 there): f(b)
  // becomes 1 in what every caller evaluates; its angle is off the exact map's by the anchors' error
  // (the square at 200 pieces: 3e-8, ~10 boundary_modulus_error; eq. 4.9 evaluated on the boundary
  // is no better, its |f| is off by 2.5e-7)
  const cd fb = riemann_points_log_derivative(sol, pb)[0];
  if (!(std::abs(fb) > 0.5) || !std::isfinite(std::abs(fb)))
    throw InternalError("normalise_riemann", "the boundary point's image is not on the circle");
  const double turn = -std::arg(fb);
  sol.mobius_rotation *= std::polar(1.0, turn);
  // f_direct = (z - z0) exp(g): adding i turn to every coefficient adds it to g (sum_c C_c = 1)
  sol.direct_coefficients.array() += cd(0, turn);
}

RiemannInverseTable riemann_inverse_table(const RiemannSolution& sol, double max_edge_length) {
  const PlanarMesh pm = triangulate_cage(sol.cage, max_edge_length);
  RiemannInverseTable tb;
  tb.z = pm.z;
  tb.F = pm.F;
  tb.f = riemann_points(sol, pm.z);
  tb.grid = std::clamp(static_cast<int>(std::sqrt(double(pm.F.rows()) / 2)), 1, 512);
  tb.cells.assign(static_cast<size_t>(tb.grid) * tb.grid, {});
  for (int t = 0; t < pm.F.rows(); ++t) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int c = 0; c < 3; ++c) {
      const cd f = tb.f[pm.F(t, c)];
      x0 = std::min(x0, f.real()), x1 = std::max(x1, f.real());
      y0 = std::min(y0, f.imag()), y1 = std::max(y1, f.imag());
    }
    for (int y = cell_of(y0, tb.grid); y <= cell_of(y1, tb.grid); ++y)
      for (int x = cell_of(x0, tb.grid); x <= cell_of(x1, tb.grid); ++x) tb.cells[static_cast<size_t>(y * tb.grid + x)].push_back(t);
  }
  return tb;
}

namespace {

/// The inverse at points already checked to lie in the closed disk, solved together.
Eigen::VectorXcd invert_batch(const RiemannSolution& sol, const RiemannInverseTable& table, const Eigen::VectorXcd& w) {
  const long m = w.size();
  Eigen::VectorXcd z(m);
  std::vector<long> boundary, inner;
  for (long i = 0; i < m; ++i) (std::abs(w[i]) >= 1 - 1e-13 ? boundary : inner).push_back(i);
  invert_on_boundary(sol, w, boundary, z);
  if (inner.empty()) return z;
  const long k = static_cast<long>(inner.size());
  Eigen::VectorXcd zi(k), wi(k);
  for (long q = 0; q < k; ++q) {
    wi[q] = w[inner[static_cast<size_t>(q)]];
    zi[q] = start_point(table, wi[q]);
  }
  // Newton, every point on its own (a point's iterates depend on its w alone); steps below 1e-15 of
  // the cage's scale stop it (the L at 96 pieces: 454 points, all but 13 within 8 steps, the last
  // few stalled at rounding)
  const double tiny = 1e-15 * sol.refined.scale;
  std::vector<long> active(static_cast<size_t>(k));
  for (long q = 0; q < k; ++q) active[static_cast<size_t>(q)] = q;
  for (int it = 0; it < 40 && !active.empty(); ++it) {
    const long a = static_cast<long>(active.size());
    Eigen::VectorXcd za(a);
    for (long q = 0; q < a; ++q) za[q] = zi[active[static_cast<size_t>(q)]];
    const Eigen::VectorXcd fa = riemann_points(sol, za);
    // f' = exp(h) times the automorphism's derivative at the raw image, here m^-1(f) (riemann_derivative
    // without a second anchored integral: the raw image only scales the step)
    const Eigen::VectorXcd h =
        row_blocked_product(generalized_cauchy(sol.refined, za), Eigen::MatrixXcd(sol.coefficients)).col(0);
    Eigen::VectorXcd da(a);
    for (long q = 0; q < a; ++q) {
      const cd den = 1.0 - std::conj(sol.mobius_centre) * raw_of(sol, fa[q]);
      da[q] = sol.mobius_rotation * (1 - std::norm(sol.mobius_centre)) / (den * den) * std::exp(h[q]);
    }
    Eigen::VectorXcd step(a);
    for (long q = 0; q < a; ++q) step[q] = (fa[q] - wi[active[static_cast<size_t>(q)]]) / da[q];
    // halve a step that leaves the cage
    Eigen::VectorXcd next = za - step;
    for (int halve = 0; halve < 40; ++halve) {
      const auto in = inside_cage(sol.cage, next);
      bool all = true;
      for (long q = 0; q < a; ++q)
        if (!in[q] || !std::isfinite(next[q].real()) || !std::isfinite(next[q].imag())) {
          step[q] *= 0.5;
          next[q] = za[q] - step[q];
          all = false;
        }
      if (all) break;
    }
    std::vector<long> still;
    for (long q = 0; q < a; ++q) {
      const long i = active[static_cast<size_t>(q)];
      zi[i] = next[q];
      if (std::abs(step[q]) > tiny) still.push_back(i);
    }
    active.swap(still);
  }
  for (long q = 0; q < k; ++q) z[inner[static_cast<size_t>(q)]] = zi[q];
  return z;
}

}  // namespace

Eigen::VectorXcd riemann_inverse(const RiemannSolution& sol, const RiemannInverseTable& table, const Eigen::VectorXcd& w) {
  const long m = w.size();
  for (long i = 0; i < m; ++i)
    if (!std::isfinite(w[i].real()) || !std::isfinite(w[i].imag()) || std::abs(w[i]) > 1 + 1e-9)
      refuse_cage_point(i, w[i], "lies outside the unit disk (the Riemann map's image)");
  // One point at a time: the products inside (generalized Cauchy coordinates times coefficients,
  // row_blocked_product) give a row the same bytes only at the same position in its block, and a
  // batch of Newton iterates shifts its rows as points converge. Alone, a point's result depends on
  // its w alone, so a job's frames are the same bytes whole or blocked (--max-memory) and under any
  // compiler's kernels.
  Eigen::VectorXcd z(m);
  Eigen::VectorXcd one(1);
  for (long i = 0; i < m; ++i) {
    one[0] = w[i];
    z[i] = invert_batch(sol, table, one)[0];
  }
  return z;
}

}  // namespace deform
