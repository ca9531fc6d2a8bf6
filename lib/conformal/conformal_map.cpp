#include "conformal/conformal_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "conformal/generalized_cauchy.hpp"
#include "core/error.hpp"
#include "planar/cage.hpp"

namespace deform {
namespace {
using cd = std::complex<double>;

/// The exponent gamma of f' ~ |w - z_j|^gamma at every refined vertex: at singular vertex i, of
/// interior angle alpha (pi minus the turning angle, in (0, 2 pi)), theta jumps by theta^+ - theta^-,
/// which turns the image's boundary further by that much: the image angle is beta = alpha - (theta^+ -
/// theta^-), and f ~ (z - z_j)^(beta / alpha) there (thesis 4.3.1), so gamma = beta / alpha - 1. Zero at
/// regular vertices. Kept above -1 (beta > 0), where f' stays integrable.
Eigen::VectorXd corner_exponents(const RefinedCage& rc, const Eigen::VectorXd& theta) {
  const long r = rc.z.size();
  Eigen::VectorXd gamma = Eigen::VectorXd::Zero(r);
  for (long i = 0; i < rc.vertex_of.size(); ++i) {
    const long j = rc.vertex_of[i];
    const double alpha = interior_angle(rc.z, j);
    const double jump = theta[2 * i + 1] - theta[2 * i];
    gamma[j] = std::max(-jump / alpha, -1 + 1e-6);
    if (std::abs(gamma[j]) < 1e-12) gamma[j] = 0;
  }
  return gamma;
}

/// The weights of the boundary fit of f (boundary_integral): the samples' Gauss weights per piece
/// length, raised near the corners where f' vanishes (opt.vanishing).
Eigen::VectorXd boundary_fit_weights(const Cage& cage, const RefineOptions& opt, const RefinedCage& refined,
                                     const BoundaryQuadrature& samples) {
  // Every piece weighs the same in the fit of f (the samples' Gauss weights without the piece's
  // length): with arc-length weights the tiny graded pieces at a corner count for nothing, their
  // values are left free, and f' = (value error) / (piece length) there may point anywhere
  // (tests/conformal/test_bar_triangle.cpp: with both this and the corner quadrature undone, 4.1
  // degrees of direction error on the edges and a mapped point 30% of its edge off the line). The
  // Dirichlet fit of theta keeps its arc-length weights (4.5).
  Eigen::VectorXd wfit = samples.weight;
  {
    const long r = refined.z.size(), per = wfit.size() / r;
    for (long i = 0; i < wfit.size(); ++i) {
      const long j = i / per;
      wfit[i] /= std::abs(refined.z[(j + 1) % r] - refined.z[j]);
    }
  }
  // At a corner a key opens, f' ~ r^gamma vanishes (gamma > 0), and the image edge's direction
  // there is arg f' of the fit, whose error is about uniform in absolute terms: larger than f'
  // itself near the corner. So the samples within rho (the corner's shorter edge) of it weigh
  // (rho / r)^(2 gamma + 1) more: the fit's error relative to f' ~ r^gamma over pieces ~ r long
  // stays small. r is capped below at rho / 10: in-between frames (smaller exponents, theta
  // blends, 4.3.3) pay for weights sized for the key. Figures: docs/PERFORMANCE.md, "Figure 4.9
  // side by side"; history: docs/PERFORMANCE_HISTORY.md, "Bar to triangle".
  const long n = cage.z.size();
  for (long v = 0; v < n && v < static_cast<long>(opt.vanishing.size()); ++v) {
    const double gamma = opt.vanishing[static_cast<size_t>(v)];
    if (!(gamma > 0) || !std::isfinite(gamma)) continue;
    const double rho = std::min(std::abs(cage.z[v] - cage.z[(v + n - 1) % n]), std::abs(cage.z[(v + 1) % n] - cage.z[v]));
    for (long i = 0; i < wfit.size(); ++i) {
      const double r = std::max(std::abs(samples.w[i] - cage.z[v]), 0.1 * rho);
      if (r < rho) wfit[i] *= std::pow(rho / r, 2 * gamma + 1);
    }
  }
  return wfit;
}

/// The scale lambda and shift of f = lambda d + shift that meet the anchor (4.7.2): f(anchor) =
/// target, |f'(anchor)| = scale.
void place_by_anchor(const ConformalPrecompute& pre, const Eigen::VectorXcd& d, const Placement& placement,
                     double& lambda, cd& shift) {
  const char* where = "conformal_coefficients";
  if (pre.anchor_coords.rows() != 1) throw InternalError(where, "the map is placed by an anchor, but no anchor point was given");
  if (!(placement.scale > 0) || !std::isfinite(placement.scale))
    throw InternalError(where, "the anchor's scale must be a finite number > 0");
  if (!std::isfinite(placement.target.real()) || !std::isfinite(placement.target.imag()))
    throw InternalError(where, "the anchor's target is not finite");
  const cd fa = (pre.anchor_coords * d)(0, 0), dfa = (pre.anchor_derivs * d)(0, 0);
  if (!(std::abs(dfa) > 0)) throw RuntimeFailure("conformal map: the derivative vanished at the anchor point");
  lambda = placement.scale / std::abs(dfa);
  shift = placement.target - lambda * fa;
}

/// The scale lambda and shift of f = lambda d + shift that fit the mapped cage vertices to the
/// target cage in least squares (4.7.2).
void place_by_cage(const ConformalPrecompute& pre, const Eigen::VectorXcd& d, const Placement& placement,
                   double& lambda, cd& shift) {
  const char* where = "conformal_coefficients";
  const long n = pre.vertex_coords.rows();
  if (placement.cage.size() != n) {
    std::ostringstream m;
    m << "the target cage has " << placement.cage.size() << " vertices; the cage has " << n;
    throw InternalError(where, m.str());
  }
  if (!placement.cage.allFinite()) throw InternalError(where, "the target cage has a non-finite coordinate");
  const Eigen::VectorXcd v = pre.vertex_coords * d;
  const cd vm = v.mean(), qm = placement.cage.mean();
  double num = 0, den = 0, qq = 0;
  for (long i = 0; i < n; ++i) {
    num += std::real(std::conj(v[i] - vm) * (placement.cage[i] - qm));
    den += std::norm(v[i] - vm);
    qq += std::norm(placement.cage[i] - qm);
  }
  if (!(den > 0)) throw RuntimeFailure("conformal map: the mapped cage vertices coincide");
  // scale >= 0 by construction of the rotation (theta); a negative fit means the target disagrees
  // with the angles by a half turn: fall back to matching the spread
  lambda = num > 0 ? num / den : std::sqrt(qq / den);
  shift = qm - lambda * vm;
}

}  // namespace

ConformalPrecompute build_conformal(const Cage& cage, const Eigen::VectorXi& singular_in, const RefineOptions& opt,
                                    const Eigen::VectorXcd& points, const std::optional<cd>& anchor_point,
                                    AntiderivativeMethod method) {
  const Eigen::VectorXi singular = check_singular(cage, singular_in);
  if (anchor_point && !strictly_inside(cage, *anchor_point)) {
    std::ostringstream m;
    m.precision(10);
    m << "the anchor point (" << anchor_point->real() << ", " << anchor_point->imag()
      << ") is not strictly inside the cage";
    throw InternalError("build_conformal", m.str());
  }
  // the Dirichlet system of theta's 2p basis functions (the columns of S, 4.8)
  BoundarySystem b = build_boundary_system(
      cage, singular, opt, [](const RefinedCage& rc, const BoundaryQuadrature& q) { return theta_sampling(rc, q); });
  ConformalPrecompute pre;
  pre.refined = std::move(b.refined);
  pre.report = b.report;
  // Hilbert coordinates at the samples: H_i = sum_c C_c T_ci, T = C^+ S (4.8)
  pre.hilbert_at_samples = b.coords * b.solution;
  pre.method = method;
  if (method == AntiderivativeMethod::derivative_fit) {
    pre.antiderivative = factor_antiderivative(generalized_cauchy_d1(pre.refined, b.samples.w), b.samples.weight);
  } else {
    pre.antiderivative = factor_boundary_fit(b.coords, boundary_fit_weights(cage, opt, pre.refined, b.samples));
    pre.integration = gauss_integration(static_cast<int>(b.samples.w.size() / pre.refined.z.size()));
  }
  pre.samples = std::move(b.samples);
  pre.coords = generalized_cauchy(pre.refined, points);
  if (anchor_point) {
    Eigen::VectorXcd a(1);
    a[0] = *anchor_point;
    pre.anchor_coords = generalized_cauchy(pre.refined, a);
    pre.anchor_derivs = generalized_cauchy_d1(pre.refined, a);
  }
  pre.vertex_coords = generalized_cauchy(pre.refined, cage.z);
  return pre;
}

Eigen::VectorXcd conformal_coefficients(const ConformalPrecompute& pre, const Eigen::VectorXd& theta,
                                        const Placement& placement, double* residual) {
  const long p2 = pre.hilbert_at_samples.cols();
  if (theta.size() != p2) {
    std::ostringstream m;
    m << "has " << theta.size() << " angles; the cage has " << p2 / 2 << " singular vertices (" << p2
      << " angles: one before and one after each)";
    throw InternalError("conformal_coefficients", m.str());
  }
  if (!theta.allFinite()) throw InternalError("conformal_coefficients", "an angle is not finite");
  // g = Log f' = i H(theta) at the samples; its real part's constant is the free global scale, so it is
  // shifted to a maximum of 0 before exp (no overflow for any theta)
  Eigen::VectorXcd g = cd(0, 1) * (pre.hilbert_at_samples * theta.cast<cd>());
  g.array() -= g.real().maxCoeff();
  const Eigen::VectorXcd fprime = g.array().exp();
  Eigen::VectorXcd d =
      pre.method == AntiderivativeMethod::derivative_fit
          ? antiderivative_solve(pre.antiderivative, fprime, residual)
          : antiderivative_solve(pre.antiderivative,
                                 integrate_along_boundary(pre.refined, pre.samples, pre.integration, fprime,
                                                          corner_exponents(pre.refined, theta)),
                                 residual);
  double lambda;
  cd shift;
  if (placement.mode == Placement::Mode::anchor)
    place_by_anchor(pre, d, placement, lambda, shift);
  else
    place_by_cage(pre, d, placement, lambda, shift);
  // sum_c C_c = 1 (constant reproduction): a translation is added to every coefficient
  Eigen::VectorXcd c = lambda * d;
  c.array() += shift;
  if (!c.allFinite()) throw RuntimeFailure("conformal map: the coefficients are not finite");
  return c;
}

Eigen::VectorXd derivative_modulus(const Eigen::MatrixXcd& derivs, const Eigen::VectorXcd& c) {
  return (derivs * c).cwiseAbs();
}

}  // namespace deform
