#pragma once
// Sampling of the cage boundary for the least-squares coordinates (Szegő 3.3.1, P2P 3.3.2): the
// k-sampling w = H z of the thesis, with arc-length quadrature weights.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "planar/cage.hpp"

namespace deform {

/// Midpoint samples strictly inside the edges (never at vertices, where derivative coordinates are
/// singular, docs/DESIGN.md section 2), each carrying the arc length it stands for.
struct BoundarySamples {
  Eigen::VectorXcd w;       ///< k sample points, w = H z
  Eigen::VectorXd length;   ///< k arc lengths (quadrature weights of the boundary integral)
  Eigen::VectorXi edge;     ///< k edge indices j (edge j runs z_j -> z_{j+1})
  Eigen::VectorXd t;        ///< k parameters in (0, 1): w = (1 - t) z_j + t z_{j+1}
  Eigen::SparseMatrix<double> H;  ///< k by n sampling matrix, rows (1 - t, t); rows sum to 1
};

/// Sample the cage with `per_edge` samples per edge on average, distributed by edge length (so the
/// spacing is roughly uniform), at least `min_per_edge` on every edge.
///
/// @param cage          n vertices
/// @param per_edge      mean samples per edge (density of the boundary quadrature), >= 1
/// @param min_per_edge  lower bound per edge, >= 1
/// @return              k >= n * min_per_edge samples
BoundarySamples sample_boundary(const Cage& cage, double per_edge, int min_per_edge = 4);

/// Apply the sampling to per-vertex values: H * f, the piecewise-linear function at the samples.
Eigen::VectorXcd sample_values(const BoundarySamples& s, const Eigen::VectorXcd& f);

}  // namespace deform
