#include "planar/mls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace deform {
namespace {

using cd = std::complex<double>;

double controls_scale(const Eigen::VectorXcd& c) {
  return std::hypot(c.real().maxCoeff() - c.real().minCoeff(), c.imag().maxCoeff() - c.imag().minCoeff());
}

void check_controls(const Eigen::VectorXcd& controls, double alpha) {
  if (!(alpha > 0)) throw InternalError("mls", "alpha must be positive");
  if (controls.size() < 2 || !(controls_scale(controls) > 0))
    throw InternalError("mls", "needs at least 2 distinct control points (a similarity has 2 complex unknowns)");
  if (!controls.allFinite()) throw InternalError("mls", "a control point is not a finite number");
}

/// Floor of log(w / w_nearest) for alpha != 1 (see mls_coordinates).
constexpr double kMinLogWeight = -600;

constexpr int kBlock = 64;  // points per block handed to a kernel

// Four points per SIMD vector (GCC/Clang vector extension: ymm in the AVX2 clone, pairs of xmm in
// the baseline build). The eight sums stay in registers for the whole pass over the controls.
typedef double v4d __attribute__((vector_size(32)));

/// The MLS sums for kBlock points against all controls, then the closed form. d = p_i - z; weights
/// w = 1/max(|d|^2, eps2)^alpha (the clamp turns an exact hit into a weight so large that the other
/// controls vanish below rounding: the limit g = q_k, never inf/inf).
template <bool kAlphaOne>
inline __attribute__((always_inline)) void mls_block(const double* px, const double* py, const double* qx,
                                                     const double* qy, const double* cx, const double* cy, long p,
                                                     double alpha, double eps2, const double* zx, const double* zy,
                                                     double* gx, double* gy) {
  for (int b = 0; b < kBlock; b += 4) {
    v4d x, y;
    __builtin_memcpy(&x, zx + b, sizeof x);
    __builtin_memcpy(&y, zy + b, sizeof y);
    const v4d zero = {0, 0, 0, 0}, e2 = zero + eps2;
    v4d W = zero, WX = zero, WY = zero, QX = zero, QY = zero, SX = zero, SY = zero, R = zero;
    // alpha != 1: weights relative to the nearest control's, w = (r2_min / r2)^alpha <= 1. The map is
    // invariant to a common scale of the weights (q*, d* and n / mu are ratios), and |d|^(-2 alpha)
    // itself overflows or underflows for large alpha: alpha = 1e308 gave 0/0 and NaN frames.
    double log_min[4] = {0, 0, 0, 0};
    if (!kAlphaOne) {
      v4d m = zero + std::numeric_limits<double>::max();
      for (long i = 0; i < p; ++i) {
        const v4d dx = px[i] - x, dy = py[i] - y;
        const v4d r2 = dx * dx + dy * dy;
        m = r2 < m ? r2 : m;
      }
      m = m > e2 ? m : e2;
      for (int l = 0; l < 4; ++l) log_min[l] = std::log(m[l]);
    }
    for (long i = 0; i < p; ++i) {
      const v4d dx = px[i] - x, dy = py[i] - y;
      v4d r2 = dx * dx + dy * dy;
      r2 = r2 > e2 ? r2 : e2;
      v4d w;
      if (kAlphaOne) {
        w = 1.0 / r2;
      } else {
        for (int l = 0; l < 4; ++l) w[l] = std::exp(std::max(-alpha * (std::log(r2[l]) - log_min[l]), kMinLogWeight));
        R += w * r2;  // for alpha = 1 every w |d|^2 is 1: R = p
      }
      W += w;
      WX += w * dx;
      WY += w * dy;
      QX += w * qx[i];
      QY += w * qy[i];
      SX += w * cx[i];  // w q conj(p), p relative to the controls' centre (see warp_driver)
      SY += w * cy[i];
    }
    if (kAlphaOne) R = zero + static_cast<double>(p);
    // sum w q conj(d) = sum w q conj(p) - conj(z) sum w q
    SX -= x * QX + y * QY;
    SY -= x * QY - y * QX;
    const v4d iw = 1.0 / W;
    const v4d dsx = WX * iw, dsy = WY * iw;  // d* = p* - z
    const v4d qsx = QX * iw, qsy = QY * iw;  // q*
    const v4d mu = R - W * (dsx * dsx + dsy * dsy);
    // sum w q^ conj(p^) = sum w q conj(d) - w* q* conj(d*)
    const v4d nx = SX - W * (qsx * dsx + qsy * dsy);
    const v4d ny = SY - W * (qsy * dsx - qsx * dsy);
    // g = q* - d* (n / mu); mu = 0 only at an exact hit of a lone heavy control, where d* = 0 too
    const v4d pos = mu > zero ? mu : zero + 1.0;
    const v4d tx = mu > zero ? nx / pos : zero, ty = mu > zero ? ny / pos : zero;
    const v4d ox = qsx - (dsx * tx - dsy * ty), oy = qsy - (dsx * ty + dsy * tx);
    __builtin_memcpy(gx + b, &ox, sizeof ox);
    __builtin_memcpy(gy + b, &oy, sizeof oy);
  }
}

template <bool kAlphaOne>
void mls_block_default(const double* px, const double* py, const double* qx, const double* qy, const double* cx,
                       const double* cy, long p, double alpha, double eps2, const double* zx, const double* zy,
                       double* gx, double* gy) {
  mls_block<kAlphaOne>(px, py, qx, qy, cx, cy, p, alpha, eps2, zx, zy, gx, gy);
}

// The same code compiled for AVX2: 4 doubles per instruction instead of SSE2's 2 (the project
// builds for baseline x86-64). Picked at run time by the CPU's flags. Deliberately without FMA, so
// that a*b+c rounds as in the baseline path and results do not depend on the CPU.
template <bool kAlphaOne>
__attribute__((target("avx2"))) void mls_block_avx2(const double* px, const double* py, const double* qx,
                                                    const double* qy, const double* cx, const double* cy, long p,
                                                    double alpha, double eps2, const double* zx, const double* zy,
                                                    double* gx, double* gy) {
  mls_block<kAlphaOne>(px, py, qx, qy, cx, cy, p, alpha, eps2, zx, zy, gx, gy);
}

using BlockFn = void (*)(const double*, const double*, const double*, const double*, const double*, const double*,
                         long, double, double, const double*, const double*, double*, double*);

BlockFn pick_block(bool alpha_one) {
  const bool avx2 = __builtin_cpu_supports("avx2");
  if (alpha_one) return avx2 ? &mls_block_avx2<true> : &mls_block_default<true>;
  return avx2 ? &mls_block_avx2<false> : &mls_block_default<false>;
}

/// Shared driver: `point(i)` gives point i; results to out[i].
template <class PointFn>
void warp_driver(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets, long m, double alpha,
                 PointFn point, cd* out) {
  check_controls(controls, alpha);
  if (targets.size() != controls.size())
    throw InternalError("mls", std::to_string(targets.size()) + " targets for " + std::to_string(controls.size()) +
                                   " control points");
  const long p = controls.size();
  // Work relative to the controls' bounding-box centre o: the sums then hold magnitudes of the
  // image size, not of its absolute position, so sum w q conj(p) - conj(z) sum w q cancels less.
  const cd o(0.5 * (controls.real().minCoeff() + controls.real().maxCoeff()),
             0.5 * (controls.imag().minCoeff() + controls.imag().maxCoeff()));
  const Eigen::VectorXcd pc = (controls.array() - o).matrix();
  const Eigen::VectorXcd qpc = (targets.array() * pc.array().conjugate()).matrix();
  const Eigen::VectorXd px = pc.real(), py = pc.imag(), qx = targets.real(), qy = targets.imag();
  const Eigen::VectorXd cx = qpc.real(), cy = qpc.imag();
  const double eps = 1e-12 * controls_scale(controls);
  const BlockFn block = pick_block(alpha == 1.0);
  const long blocks = (m + kBlock - 1) / kBlock;
  parallel_for(blocks, 16, [&](long b0, long b1) {
    alignas(64) double zx[kBlock], zy[kBlock], gx[kBlock], gy[kBlock];
    for (long blk = b0; blk < b1; ++blk) {
      const long i0 = blk * kBlock, cnt = std::min<long>(kBlock, m - i0);
      for (long b = 0; b < kBlock; ++b) {
        const cd z = point(i0 + std::min(b, cnt - 1)) - o;  // pad the last block with a real point
        zx[b] = z.real();
        zy[b] = z.imag();
      }
      block(px.data(), py.data(), qx.data(), qy.data(), cx.data(), cy.data(), p, alpha, eps * eps, zx, zy, gx, gy);
      for (long b = 0; b < cnt; ++b) out[i0 + b] = cd(gx[b], gy[b]);
    }
  });
}

}  // namespace

Eigen::MatrixXcd mls_coordinates(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& points, double alpha) {
  check_controls(controls, alpha);
  const long p = controls.size(), m = points.size();
  const double eps = 1e-12 * controls_scale(controls);
  Eigen::MatrixXcd M(m, p);
  parallel_for(m, 256, [&](long b, long e) {
    Eigen::VectorXd w(p);
    for (long r = b; r < e; ++r) {
      const cd z = points[r];
      long hit = -1;
      for (long i = 0; i < p; ++i) {
        const double d = std::abs(controls[i] - z);
        if (d <= eps) {
          hit = i;
          break;
        }
        w[i] = std::log(d);
      }
      if (hit >= 0) {  // the limit at a control: interpolation, M_i = delta_ik
        M.row(r).setZero();
        M(r, hit) = 1;
        continue;
      }
      // only ratios w_i / w* enter: weights relative to the nearest control, in the log domain, stay
      // finite next to a control and never underflow all together far away
      const double dmin = w.minCoeff();
      // The exponent is clamped at -600 (weights below 1e-260 of the nearest's change nothing at
      // double precision): for a large alpha every other weight underflowed to 0, mu was 0 and the
      // row 0/0; clamped, the row is the limit (the similarity of the nearest controls).
      for (long i = 0; i < p; ++i)
        w[i] = w[i] > dmin ? std::exp(std::max(-alpha * (w[i] - dmin) * 2, kMinLogWeight)) : 1.0;  // 2 alpha may be inf
      const double ws = w.sum();
      cd ps = 0;
      for (long i = 0; i < p; ++i) ps += w[i] * controls[i];
      ps /= ws;
      double mu = 0;  // mu / w*, with w normalized: sum w |p^|^2
      for (long i = 0; i < p; ++i) mu += w[i] * std::norm(controls[i] - ps);
      for (long i = 0; i < p; ++i)
        M(r, i) = w[i] / ws + w[i] * std::conj(controls[i] - ps) * (z - ps) / mu;
    }
  });
  return M;
}

Eigen::VectorXcd mls_warp(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                          const Eigen::VectorXcd& points, double alpha) {
  Eigen::VectorXcd out(points.size());
  warp_driver(controls, targets, points.size(), alpha, [&](long i) { return points[i]; }, out.data());
  return out;
}

Eigen::VectorXcd mls_warp_grid(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets, cd origin,
                               double spacing, int width, int height, double alpha) {
  const long m = static_cast<long>(width) * height;
  Eigen::VectorXcd out(m);
  warp_driver(controls, targets, m, alpha,
              [&](long i) { return origin + spacing * cd(static_cast<double>(i % width), static_cast<double>(i / width)); },
              out.data());
  return out;
}

void mls_wirtinger(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets, const Eigen::VectorXcd& points,
                   double alpha, Eigen::VectorXcd& fz, Eigen::VectorXcd& fzbar) {
  const double h = 1e-6 * controls_scale(controls);
  const Eigen::VectorXcd fxp = mls_warp(controls, targets, (points.array() + h).matrix(), alpha);
  const Eigen::VectorXcd fxm = mls_warp(controls, targets, (points.array() - h).matrix(), alpha);
  const Eigen::VectorXcd fyp = mls_warp(controls, targets, (points.array() + cd(0, h)).matrix(), alpha);
  const Eigen::VectorXcd fym = mls_warp(controls, targets, (points.array() - cd(0, h)).matrix(), alpha);
  const Eigen::VectorXcd fx = (fxp - fxm) / (2 * h), fy = (fyp - fym) / (2 * h);
  fz = 0.5 * (fx - cd(0, 1) * fy);
  fzbar = 0.5 * (fx + cd(0, 1) * fy);
}

}  // namespace deform
