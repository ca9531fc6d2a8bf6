#pragma once
// Which shape points carry the derivative coordinates of the per-frame |f'| figures. D1 (points by
// coordinate functions) costs as much memory as the map itself, so the figures are taken on an even
// subsample of at most kDerivativeSamples points, off the cage vertices (where derivative coordinates
// are singular).
#include <Eigen/Core>

#include "planar/cage.hpp"

namespace deform {

/// The most shape points the per-frame derivative figures are evaluated at (also what a memory
/// estimate of those figures counts).
constexpr Eigen::Index kDerivativeSamples = 20000;

/// Stride of the subsample: every stride-th of m candidates keeps at most max_points of them,
/// stride = max(1, ceil(m / max_points)); ceil(m / stride) points are kept.
///
/// @param m           number of candidate points, >= 0
/// @param max_points  the most points to keep, >= 1
/// @return            the stride, >= 1 (1 when m <= max_points)
/// @throws InternalError if max_points < 1
Eigen::Index derivative_sample_stride(Eigen::Index m, Eigen::Index max_points = kDerivativeSamples);

/// The points where derivative figures are evaluated: of the points off the cage vertices
/// (points_off_vertices: farther than 1e-12 * cage_scale from every vertex), in their order, every
/// stride-th from the first, stride = derivative_sample_stride(their count, max_points).
///
/// @param cage        n vertices
/// @param points      m shape points
/// @param max_points  the most points to return, >= 1
/// @return            k <= max_points points: points[off[0]], points[off[stride]], ...
/// @throws InternalError if max_points < 1
Eigen::VectorXcd derivative_sample_points(const Cage& cage, const Eigen::VectorXcd& points,
                                          Eigen::Index max_points = kDerivativeSamples);

}  // namespace deform
