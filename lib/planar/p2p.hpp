#pragma once
// Point-to-point Cauchy-Green coordinates (thesis section 3.3.2): p control points inside the cage,
// a smoothness term on the second derivative along the boundary; g(z) = sum_k C_k(z) (N q)_k.
#include <Eigen/Core>

#include "planar/cage.hpp"

namespace deform {

/// The n by p matrix N mapping control targets q to Cauchy-Green coefficients c = N q (the first p
/// columns of A^+, A = [C(r); lambda' W D]), minimizing
///     sum_i |g(r_i) - q_i|^2 + lambda^2 L^3 \oint |g''(w)|^2 ds,        L = cage_scale(cage).
/// The L^3 makes lambda scale-free: the same lambda bends a cage of 100 or of 2000 pixels alike (the
/// thesis's lambda is lambda L^{3/2}; its energy mixes px^2 with 1/px). D holds the second-derivative
/// coordinates (eq. 3.13, their own limits on open edges) at sample_boundary's midpoints, W the
/// sqrt(arc length) quadrature weights. Solved by a complete orthogonal decomposition of A.
///
/// Near a cage corner g'' grows like 1/distance unless the map is locally a similarity there, so the
/// discretized smoothness integral is dominated by the samples next to the corners and its weight
/// grows with per_edge: keep per_edge fixed when tuning lambda. Measured on the 22-vertex giraffe
/// test cage with 8 controls displaced ~12 px: max control miss 6.8 px at lambda 1e-4, 0.67 at
/// 1e-5, 0.014 at 1e-6, 1.5e-4 at 1e-7 (falling as lambda^2).
///
/// Per frame only q changes: c = N q (n by p times p), or directly g = (K N) q with K the
/// Cauchy-Green coordinates of the shape points (p2p_coordinates).
///
/// @param cage      n vertices
/// @param controls  p >= 1 control points r_i inside the cage or on it
/// @param lambda    smoothness weight >= 0 (small: controls met closely; 0 needs p >= n)
/// @param per_edge  mean boundary samples per edge
/// @return          n by p; N 1 = 1 and N r = z (Theorem A4): constant and linear precision
/// @throws InputError("", ...) for a control point outside the cage
Eigen::MatrixXcd p2p_matrix(const Cage& cage, const Eigen::VectorXcd& controls, double lambda,
                            double per_edge = 16);

/// p2p_matrix with derivative handles (thesis 3.3.2: a control may also prescribe g'(r), a rotation
/// and a scale): m more rows in the same least squares,
///     sum_i |g(r_i) - q_i|^2 + (mu L)^2 sum_j |g'(h_j) - d_j|^2 + lambda^2 L^3 \oint |g''(w)|^2 ds,
/// so c = N [q; d] with N of p + m columns. g' has no unit while g does (px): the factor L =
/// cage_scale(cage) weighs a derivative miss of 1 like a position miss of L px, so mu is scale-free.
/// With no handle (m = 0) A, the solve and N are those of p2p_matrix, bit for bit. N [r; 1] = z
/// (the identity meets every position and every derivative 1 and has g'' = 0) and N [1; 0] = 1.
///
/// @param cage               n vertices
/// @param controls           p >= 1 control points r_i inside the cage or on it
/// @param derivative_points  m >= 0 handle points h_j inside the cage (in practice some of the r_i)
/// @param derivative_weight  mu > 0
/// @param lambda             smoothness weight >= 0
/// @param per_edge           mean boundary samples per edge
/// @return                   n by (p + m)
Eigen::MatrixXcd p2p_matrix(const Cage& cage, const Eigen::VectorXcd& controls,
                            const Eigen::VectorXcd& derivative_points, double derivative_weight, double lambda,
                            double per_edge);

}  // namespace deform
