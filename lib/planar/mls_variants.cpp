#include "planar/mls_variants.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "planar/mls.hpp"

namespace deform {
namespace {

using cd = std::complex<double>;

/// Floor of log(w / w_nearest), as in mls.cpp: weights below e^-600 of the nearest's change nothing
/// at double precision, and unclamped they underflow all together for a large alpha.
constexpr double kMinLogWeight = -600;

double controls_scale(const Eigen::VectorXcd& c) {
  return std::hypot(c.real().maxCoeff() - c.real().minCoeff(), c.imag().maxCoeff() - c.imag().minCoeff());
}

void check_inputs(const Eigen::VectorXcd& controls, double alpha) {
  if (!(alpha > 0)) throw InternalError("mls", "alpha must be positive");
  if (controls.size() < 2 || !controls.allFinite() || !(controls_scale(controls) > 0))
    throw InternalError("mls", "needs at least 2 distinct, finite control points");
}

/// The weights at z relative to the nearest control's (w <= 1, the nearest 1): only ratios enter
/// every variant, and |d|^(-2 alpha) itself overflows next to a control or underflows far away.
/// @return  the index of a control within eps of z (the limit there is that control's), else -1
long relative_weights(const Eigen::VectorXcd& controls, cd z, double alpha, double eps, Eigen::VectorXd& w) {
  const long p = controls.size();
  if (alpha == 1.0) {  // w = |d_min|^2 / |d|^2: no log and exp per weight (the clamp would need ratios of 1e260)
    for (long i = 0; i < p; ++i) {
      w[i] = std::norm(controls[i] - z);
      if (w[i] <= eps * eps) return i;
    }
    const double dmin = w.minCoeff();
    for (long i = 0; i < p; ++i) w[i] = dmin / w[i];
    return -1;
  }
  for (long i = 0; i < p; ++i) {
    const double d = std::abs(controls[i] - z);
    if (d <= eps) return i;
    w[i] = std::log(d);
  }
  const double dmin = w.minCoeff();
  for (long i = 0; i < p; ++i)
    w[i] = w[i] > dmin ? std::exp(std::max(-alpha * (w[i] - dmin) * 2, kMinLogWeight)) : 1.0;  // 2 alpha may be inf
  return -1;
}

/// One row of affine coordinates at z (mls_affine_coordinates), into `row` (p entries).
void affine_row(const Eigen::VectorXcd& controls, cd z, double alpha, double eps, Eigen::VectorXd& w, cd* row) {
  const long p = controls.size();
  const long hit = relative_weights(controls, z, alpha, eps, w);
  if (hit >= 0) {
    for (long j = 0; j < p; ++j) row[j] = j == hit ? 1.0 : 0.0;
    return;
  }
  // Relative to z: d_i = p_i - z, p* - z = sum w d / w*, p^_i = d_i - (p* - z). Next to a control
  // (where a large alpha leaves it nearly alone) d_k is exact while p_k - p* from absolute positions
  // cancelled to a few digits.
  const double ws = w.sum();
  cd ds = 0;
  for (long i = 0; i < p; ++i) ds += w[i] * (controls[i] - z);
  ds /= ws;
  // S = sum w p^^T p^ (symmetric 2 x 2), scaled by its trace so that its determinant cannot
  // underflow when a large alpha leaves one control's weight with all others at e^-600
  double sxx = 0, sxy = 0, syy = 0;
  for (long i = 0; i < p; ++i) {
    const cd h = controls[i] - z - ds;
    sxx += w[i] * h.real() * h.real();
    sxy += w[i] * h.real() * h.imag();
    syy += w[i] * h.imag() * h.imag();
  }
  const double t = sxx + syy;
  const double a = sxx / t, b = sxy / t, c = syy / t, det = a * c - b * b;
  // (v - p*) S^-1 as a row: S^-1 = [[c, -b], [-b, a]] / (det t)
  const cd v = -ds;
  const bool regular = t > 0 && det > 0;
  const double rx = regular ? (v.real() * c - v.imag() * b) / (det * t) : 0.0;
  const double ry = regular ? (v.imag() * a - v.real() * b) / (det * t) : 0.0;
  for (long j = 0; j < p; ++j) {
    const cd h = controls[j] - z - ds;
    row[j] = w[j] / ws + w[j] * (rx * h.real() + ry * h.imag());
  }
}

/// f_r at z (mls_rigid_warp).
cd rigid_point(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets, cd z, double alpha, double eps,
               Eigen::VectorXd& w) {
  const long p = controls.size();
  const long hit = relative_weights(controls, z, alpha, eps, w);
  if (hit >= 0) return targets[hit];
  const double ws = w.sum();
  cd ps = 0, qs = 0;
  for (long i = 0; i < p; ++i) {
    ps += w[i] * (controls[i] - z);  // relative to z: sums of the image's size, not its position
    qs += w[i] * targets[i];
  }
  ps /= ws;
  qs /= ws;
  cd n = 0;  // N = sum w q^ conj(p^)
  for (long i = 0; i < p; ++i) n += w[i] * (targets[i] - qs) * std::conj(controls[i] - z - ps);
  const double len = std::abs(n);
  const cd rotation = len > 0 ? n / len : cd(1, 0);
  return qs - ps * rotation;  // (v - p*) = -ps here
}

}  // namespace

bool parse_mls_variant(const std::string& name, MlsVariant& variant) {
  if (name == "affine") variant = MlsVariant::kAffine;
  else if (name == "similarity") variant = MlsVariant::kSimilarity;
  else if (name == "rigid") variant = MlsVariant::kRigid;
  else return false;
  return true;
}

const char* mls_variant_name(MlsVariant variant) {
  switch (variant) {
    case MlsVariant::kAffine: return "affine";
    case MlsVariant::kSimilarity: return "similarity";
    case MlsVariant::kRigid: return "rigid";
  }
  return "similarity";
}

Eigen::MatrixXcd mls_affine_coordinates(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& points, double alpha) {
  check_inputs(controls, alpha);
  const long p = controls.size(), m = points.size();
  const double eps = 1e-12 * controls_scale(controls);
  // Row-major while filling (one row per point, contiguous), column-major out.
  Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m, p);
  parallel_for(m, 256, [&](long b, long e) {
    Eigen::VectorXd w(p);
    for (long r = b; r < e; ++r) affine_row(controls, points[r], alpha, eps, w, M.row(r).data());
  });
  return M;
}

Eigen::VectorXcd mls_rigid_warp(const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                                const Eigen::VectorXcd& points, double alpha) {
  check_inputs(controls, alpha);
  if (targets.size() != controls.size())
    throw InternalError("mls", std::to_string(targets.size()) + " targets for " + std::to_string(controls.size()) +
                                   " control points");
  const long p = controls.size(), m = points.size();
  const double eps = 1e-12 * controls_scale(controls);
  Eigen::VectorXcd out(m);
  parallel_for(m, 256, [&](long b, long e) {
    Eigen::VectorXd w(p);
    for (long r = b; r < e; ++r) out[r] = rigid_point(controls, targets, points[r], alpha, eps, w);
  });
  return out;
}

Eigen::VectorXcd mls_variant_warp(MlsVariant variant, const Eigen::VectorXcd& controls, const Eigen::VectorXcd& targets,
                                  const Eigen::VectorXcd& points, double alpha) {
  switch (variant) {
    case MlsVariant::kAffine:
      if (targets.size() != controls.size()) throw InternalError("mls", "one target per control point expected");
      return mls_affine_coordinates(controls, points, alpha) * targets;
    case MlsVariant::kRigid: return mls_rigid_warp(controls, targets, points, alpha);
    case MlsVariant::kSimilarity: break;
  }
  return mls_warp(controls, targets, points, alpha);
}

}  // namespace deform
