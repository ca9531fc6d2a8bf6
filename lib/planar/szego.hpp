#pragma once
// Szegő coordinates (thesis section 3.3.1): the Cauchy-Green map whose boundary values fit the
// target polygon best in L2 (eq. 3.10), G_j(z) = sum_k C_k(z) M_kj.
#include <Eigen/Core>

#include "planar/cage.hpp"

namespace deform {

/// Szegő correction matrix M = C^+ H (n by n), so that the virtual polygon is u = M f (eq. 3.11)
/// and g(z) = sum_k C_k(z) (M f)_k.
///
/// C is the k by n matrix of Cauchy-Green boundary limits at the samples of sample_boundary, H the
/// sampling matrix; both rows are weighted by sqrt(arc length) so the least squares discretizes the
/// integral of eq. 3.10. Solved by a complete orthogonal decomposition of the weighted C (never the
/// normal equations C*C of eq. 3.11, which square the condition number).
///
/// @param cage      n vertices
/// @param per_edge  mean boundary samples per edge (the sampling density k / n), distributed by edge
///                  length, at least 4 per edge
/// @return          n by n; rows sum to 1 and M z = z (Theorem A2), to rounding
Eigen::MatrixXcd szego_matrix(const Cage& cage, double per_edge = 16);

}  // namespace deform
