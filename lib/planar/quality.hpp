#pragma once
// Per-frame quality figures of a planar map (docs/DESIGN.md section 5, report.json): fit of the mapped
// boundary to the target cage, the range of |g'| (foldover check), conformal distortion.
#include <Eigen/Core>

#include "planar/boundary_samples.hpp"
#include "planar/cage.hpp"

namespace deform {

/// Precomputed boundary evaluation for fit errors: Cauchy-Green limits at boundary samples.
struct BoundaryFit {
  BoundarySamples samples;  ///< k midpoints of the source cage's edges
  Eigen::MatrixXcd C;       ///< k by n Cauchy-Green coordinates there (Appendix B limits)
};

/// Precompute the boundary evaluation once per source cage.
/// @param per_edge  mean samples per edge (use a different density than the Szegő fit, so the
///                  figure is not measured on the points that were fitted)
BoundaryFit make_boundary_fit(const Cage& cage, double per_edge = 24);

/// Distance between the mapped boundary and the target cage, in the cage's units (pixels).
struct FitError {
  double mean = 0;  ///< arc-length-weighted mean over the source boundary
  double rms = 0;   ///< arc-length-weighted root mean square: the L2 error Szegő's eq. 3.10 minimizes
  double max = 0;   ///< largest sample distance
};

/// Fit error of g = sum_j C_j c_j on the boundary: |g(w) - f(w)| at each sample w, where f(w) is
/// the corresponding point of the target cage (same edge, same parameter t): the correspondence
/// distance that Szegő's eq. 3.10 minimizes (not the distance to the nearest target point).
///
/// @param fit     from make_boundary_fit(source)
/// @param target  n target vertices, in the cage's order (see orient_like)
/// @param c       n Cauchy-Green coefficients (target itself, M target, N q, ...)
FitError fit_error(const BoundaryFit& fit, const Eigen::VectorXcd& target, const Eigen::VectorXcd& c);

/// Range of |g'| over shape points: min near 0 flags a foldover (g' = 0, the map stops being
/// conformal, thesis 4.3), max flags extreme local scale.
struct DerivativeRange {
  double min = 0, max = 0;
};

/// @param D1  m by n first-derivative coordinates (cauchy_green_d1) of the shape points
/// @param c   n coefficients
DerivativeRange derivative_range(const Eigen::Ref<const Eigen::MatrixXcd>& D1, const Eigen::VectorXcd& c);

/// Indices of the points not within 1e-12 * cage_scale of a cage vertex: derivative coordinates are
/// singular at the vertices, so per-frame |g'| figures use these points.
Eigen::VectorXi points_off_vertices(const Cage& cage, const Eigen::VectorXcd& points);

/// Conformal distortion of a planar map from its Wirtinger derivatives f_z, f_zbar at m points: the
/// largest dilatation K = (|f_z| + |f_zbar|) / (|f_z| - |f_zbar|) = sigma_max / sigma_min of the
/// Jacobian (1 for a similarity, infinite at a fold). For every holomorphic map of this module
/// (Cauchy-Green, Szegő, P2P) f_zbar = 0 and K = 1 by construction; for them the informative figure
/// is the scale ratio max|g'| / min|g'| of derivative_range. For MLS K > 1.
///
/// @return  max K over the points; +infinity if some |f_zbar| >= |f_z| (orientation reversed)
double conformal_distortion(const Eigen::VectorXcd& fz, const Eigen::VectorXcd& fzbar);

/// Everything the per-frame figures of a holomorphic planar map need, precomputed per source cage.
struct QualityContext {
  BoundaryFit fit;      ///< boundary samples and their Cauchy-Green limits
  Eigen::MatrixXcd D1;  ///< s by n first-derivative coordinates of (a subsample of) the shape points
};

/// @param cage        source cage, n vertices
/// @param shape       m shape points (mesh vertices or pixels) inside the cage or on it
/// @param max_points  |g'| is checked on at most this many of them, >= 1 (derivative_sample_points:
///                    every ceil(m / max_points)-th point off the cage vertices; the jobs use
///                    kDerivativeSamples), since D1 costs as much memory as the map itself
/// @param per_edge    boundary samples per edge for the fit error
QualityContext make_quality_context(const Cage& cage, const Eigen::VectorXcd& shape, long max_points,
                                    double per_edge = 24);

/// The per-frame figures of report.json for a holomorphic map g = sum_j C_j c_j.
struct FrameQuality {
  FitError fit;             ///< mapped boundary vs target cage, pixels
  DerivativeRange dg;       ///< min / max |g'| over the checked shape points (min ~ 0: foldover)
  double scale_ratio = 1;   ///< dg.max / dg.min: the holomorphic map's only distortion
  double conformal_distortion = 1;  ///< max sigma_max / sigma_min: 1 by construction (f_zbar = 0)
};

/// @param ctx     from make_quality_context
/// @param target  n target cage vertices (cage order)
/// @param c       n Cauchy-Green coefficients of the frame (target, M target, N q)
FrameQuality frame_quality(const QualityContext& ctx, const Eigen::VectorXcd& target, const Eigen::VectorXcd& c);

}  // namespace deform
