#pragma once
// Per-frame mapping g = K c (thesis 3.4: "the time required to multiply B by a complex n-vector"):
// K holds the precomputed coordinates of the shape points, c the frame's coefficients.
#include <Eigen/Core>

namespace deform {

/// g = K c: one complex matrix-vector product, split over fixed row blocks (each row written by one
/// thread with the same arithmetic, so the result does not depend on the thread count).
///
/// @param K  m by n coordinates (Cauchy-Green n = cage vertices; K M for Szegő; K N, n = p, for P2P)
/// @param c  n coefficients (target cage f, M f, or the control targets q)
/// @return   m mapped points
Eigen::VectorXcd map_points(const Eigen::MatrixXcd& K, const Eigen::VectorXcd& c);

/// Single-precision variant: half the memory traffic of the double product, the per-frame cost's
/// bound. Accumulates in float. Error on the test cages: see tests/planar/test_map_points.cpp and
/// the benchmark (about 1e-4 px for cages of a few hundred pixels).
Eigen::VectorXcf map_points(const Eigen::MatrixXcf& K, const Eigen::VectorXcf& c);

}  // namespace deform
