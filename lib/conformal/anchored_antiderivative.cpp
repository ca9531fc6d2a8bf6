#include "conformal/anchored_antiderivative.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "conformal/boundary_quadrature.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "core/error.hpp"

namespace deform {
namespace {
using cd = std::complex<double>;

double cross(cd u, cd v) { return u.real() * v.imag() - u.imag() * v.real(); }

constexpr int kNodes = 8;          // Gauss-Legendre nodes per panel
constexpr double kTolerance = 1e-9;  // panel error relative to the whole segment's integral
constexpr int kMaxDepth = 60;     // bisections toward a corner where exp(h) ~ r^gamma

/// int_a^b exp(h) by adaptive bisection: a panel is kept when its two halves agree with it to
/// kTolerance of the whole segment's integral. Relative to the whole segment (not to the panel):
/// at a corner end exp(h) ~ r^gamma, where every panel touching the corner has the same relative
/// error, but its share of the integral shrinks geometrically, so the bisection stops.
class SegmentIntegrator {
 public:
  SegmentIntegrator(const RefinedCage& rc, const Eigen::VectorXcd& c) : rc_(rc), c_(c) { gauss_legendre(kNodes, x_, w_); }

  SegmentIntegrator(const RefinedCage& rc, const Eigen::VectorXcd& c, bool modulus) : SegmentIntegrator(rc, c) {
    modulus_ = modulus;
  }

  cd integrate(cd a, cd b) {
    if (a == b) return 0;
    cd whole[1];
    panels(&a, &b, 1, whole);
    const double tol = kTolerance * std::abs(whole[0]);
    return refine(a, b, whole[0], tol, 0);
  }

 private:
  /// GL estimates of `count` panels [a_i, b_i], their nodes evaluated in one call
  void panels(const cd* a, const cd* b, int count, cd* out) {
    Eigen::VectorXcd z(count * kNodes);
    for (int p = 0; p < count; ++p)
      for (int g = 0; g < kNodes; ++g) z[p * kNodes + g] = a[p] + x_[g] * (b[p] - a[p]);
    const Eigen::VectorXcd h = generalized_cauchy(rc_, z) * c_;
    for (int p = 0; p < count; ++p) {
      cd s = 0;
      if (modulus_) {
        for (int g = 0; g < kNodes; ++g) s += w_[g] * std::exp(h[p * kNodes + g].real());
        out[p] = s * std::abs(b[p] - a[p]);
      } else {
        for (int g = 0; g < kNodes; ++g) s += w_[g] * std::exp(h[p * kNodes + g]);
        out[p] = s * (b[p] - a[p]);
      }
    }
  }
  cd refine(cd a, cd b, cd estimate, double tol, int depth) {
    const cd m = 0.5 * (a + b);
    const cd as[2] = {a, m}, bs[2] = {m, b};
    cd half[2];
    panels(as, bs, 2, half);
    const cd sum = half[0] + half[1];
    if (std::abs(sum - estimate) <= tol || depth >= kMaxDepth || !std::isfinite(std::abs(sum))) return sum;
    return refine(a, m, half[0], tol, depth + 1) + refine(m, b, half[1], tol, depth + 1);
  }

  const RefinedCage& rc_;
  const Eigen::VectorXcd& c_;
  std::vector<double> x_, w_;
  bool modulus_ = false;
};

}  // namespace

std::complex<double> integrate_exp_segment(const RefinedCage& rc, const Eigen::VectorXcd& log_derivative, cd a, cd b,
                                           bool modulus) {
  return SegmentIntegrator(rc, log_derivative, modulus).integrate(a, b);
}

bool segment_inside_cage(const Cage& cage, cd a, cd b) {
  const long n = cage.z.size();
  const double scale = cage_scale(cage), eps = 1e-12 * scale;
  const cd d = b - a;
  const double len = std::abs(d);
  if (len <= eps) return true;
  for (long j = 0; j < n; ++j) {
    const cd p = cage.z[j], q = cage.z[(j + 1) % n];
    // signed distances of p, q from the segment's line and of a, b from the edge's line
    const double o1 = cross(d, p - a) / len, o2 = cross(d, q - a) / len;
    const double el = std::abs(q - p);
    const double o3 = cross(q - p, a - p) / el, o4 = cross(q - p, b - p) / el;
    if (((o1 > eps && o2 < -eps) || (o1 < -eps && o2 > eps)) && ((o3 > eps && o4 < -eps) || (o3 < -eps && o4 > eps)))
      return false;
    // a vertex on the open segment: the segment may leave the cage through it
    const double along = std::real(std::conj(d) * (p - a)) / len;
    if (std::abs(o1) <= eps && along > eps && along < len - eps) return false;
  }
  Eigen::VectorXcd mid(1);
  mid[0] = 0.5 * (a + b);
  return inside_cage(cage, mid)[0];
}

Eigen::VectorXcd anchored_antiderivative(const Cage& cage, const RefinedCage& rc, const Eigen::VectorXcd& log_derivative,
                                         const Eigen::VectorXcd& anchor_points, const Eigen::VectorXcd& anchor_values,
                                         const Eigen::VectorXcd& points) {
  const auto inside = inside_cage(cage, points);
  for (long i = 0; i < points.size(); ++i)
    if (!inside[i]) refuse_cage_point(i, points[i], "lies outside the cage");
  const long a = anchor_points.size();
  SegmentIntegrator integrator(rc, log_derivative);
  Eigen::VectorXcd f(points.size());
  std::vector<double> dist(static_cast<size_t>(a));
  for (long i = 0; i < points.size(); ++i) {
    const cd z = points[i];
    for (long j = 0; j < a; ++j) dist[static_cast<size_t>(j)] = std::abs(z - anchor_points[j]);
    // the nearest anchor the point sees (ties: the lower index, so the choice is deterministic)
    long best = -1;
    for (long tries = 0; tries < a && best < 0; ++tries) {
      long j0 = -1;
      for (long j = 0; j < a; ++j)
        if (dist[static_cast<size_t>(j)] >= 0 && (j0 < 0 || dist[static_cast<size_t>(j)] < dist[static_cast<size_t>(j0)])) j0 = j;
      if (j0 < 0) break;
      if (segment_inside_cage(cage, anchor_points[j0], z))
        best = j0;
      else
        dist[static_cast<size_t>(j0)] = -1;  // seen: not visible
    }
    if (best < 0) {
      std::ostringstream m;
      m.precision(10);
      m << "Riemann map: point (" << z.real() << ", " << z.imag() << ") sees no boundary anchor";
      throw RuntimeFailure(m.str());
    }
    f[i] = anchor_values[best] + integrator.integrate(anchor_points[best], z);
  }
  return f;
}

}  // namespace deform
