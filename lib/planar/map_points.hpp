#pragma once
// Per-frame mapping g = K c (thesis 3.4: "the time required to multiply B by a complex n-vector"):
// K holds the precomputed coordinates of the shape points, c the frame's coefficients.
#include <Eigen/Core>

namespace deform {

/// g = K c: one complex matrix-vector product, split over fixed row blocks (each row written by one
/// thread with the same arithmetic, so the result does not depend on the thread count). A streaming
/// kernel on K's interleaved storage: 1.1-1.4 times the time of a plain streaming read of K.
///
/// @param K  m by n coordinates (Cauchy-Green n = cage vertices; K M for Szegő; K N, n = p, for P2P)
/// @param c  n coefficients (target cage f, M f, or the control targets q)
/// @return   m mapped points
Eigen::VectorXcd map_points(const Eigen::MatrixXcd& K, const Eigen::VectorXcd& c);
/// The same on a view (a mapped cache entry: no copy).
Eigen::VectorXcd map_points(const Eigen::Map<const Eigen::MatrixXcd>& K, const Eigen::VectorXcd& c);

/// Single-precision variant: half the memory traffic of the double product, which bounds the
/// per-frame cost. Accumulates in float. Measured cost in accuracy against the double product: max
/// 7.7e-5 px on the 22-vertex giraffe test cage (coordinates up to ~400 px, Szegő), 6e-4 px for
/// n = 272, m = 250,000 with coordinates up to 1163 px (bench_planar): about 5e-7 relative.
Eigen::VectorXcf map_points(const Eigen::MatrixXcf& K, const Eigen::VectorXcf& c);
Eigen::VectorXcf map_points(const Eigen::Map<const Eigen::MatrixXcf>& K, const Eigen::VectorXcf& c);

}  // namespace deform
