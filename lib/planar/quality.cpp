#include "planar/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "planar/cauchy_green.hpp"
#include "planar/derivative_sample.hpp"

namespace deform {

BoundaryFit make_boundary_fit(const Cage& cage, double per_edge) {
  BoundaryFit f;
  f.samples = sample_boundary(cage, per_edge);
  f.C = cauchy_green(cage, f.samples.w);
  return f;
}

FitError fit_error(const BoundaryFit& fit, const Eigen::VectorXcd& target, const Eigen::VectorXcd& c) {
  const Eigen::VectorXcd g = fit.C * c;
  const Eigen::VectorXcd f = sample_values(fit.samples, target);
  const Eigen::VectorXd d = (g - f).cwiseAbs();
  FitError e;
  e.max = d.maxCoeff();
  e.mean = d.dot(fit.samples.length) / fit.samples.length.sum();
  e.rms = std::sqrt(d.cwiseAbs2().dot(fit.samples.length) / fit.samples.length.sum());
  return e;
}

DerivativeRange derivative_range(const Eigen::Ref<const Eigen::MatrixXcd>& D1, const Eigen::VectorXcd& c) {
  const Eigen::VectorXd a = (D1 * c).cwiseAbs();
  DerivativeRange r;
  if (a.size() == 0) return r;
  r.min = a.minCoeff();
  r.max = a.maxCoeff();
  return r;
}

Eigen::VectorXi points_off_vertices(const Cage& cage, const Eigen::VectorXcd& points) {
  const double tol = 1e-12 * cage_scale(cage);
  std::vector<int> keep;
  for (long i = 0; i < points.size(); ++i) {
    bool at_vertex = false;
    for (long j = 0; j < cage.z.size() && !at_vertex; ++j) at_vertex = std::abs(points[i] - cage.z[j]) <= tol;
    if (!at_vertex) keep.push_back(static_cast<int>(i));
  }
  return Eigen::Map<Eigen::VectorXi>(keep.data(), static_cast<long>(keep.size()));
}

double conformal_distortion(const Eigen::VectorXcd& fz, const Eigen::VectorXcd& fzbar) {
  double k = 1;
  for (long i = 0; i < fz.size(); ++i) {
    const double a = std::abs(fz[i]), b = std::abs(fzbar[i]);
    if (b >= a) return std::numeric_limits<double>::infinity();
    k = std::max(k, (a + b) / (a - b));
  }
  return k;
}

QualityContext make_quality_context(const Cage& cage, const Eigen::VectorXcd& shape, long max_points, double per_edge) {
  QualityContext q;
  q.fit = make_boundary_fit(cage, per_edge);
  q.D1 = cauchy_green_d1(cage, derivative_sample_points(cage, shape, max_points));
  return q;
}

FrameQuality frame_quality(const QualityContext& ctx, const Eigen::VectorXcd& target, const Eigen::VectorXcd& c) {
  FrameQuality f;
  f.fit = fit_error(ctx.fit, target, c);
  f.dg = derivative_range(ctx.D1, c);
  f.scale_ratio = f.dg.min > 0 ? f.dg.max / f.dg.min : std::numeric_limits<double>::infinity();
  f.conformal_distortion = 1;  // holomorphic: f_zbar = 0 identically
  return f;
}

}  // namespace deform
