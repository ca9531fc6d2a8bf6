#pragma once
// Discrete Cauchy-Green coordinates (thesis eq. 3.8) and their first, second and third complex
// derivatives (Appendices C, D, E), with the interior-side limits on the cage (Appendix B).
#include <Eigen/Core>

#include "planar/cage.hpp"

namespace deform {

/// Cauchy-Green coordinates C_j(z) of eq. 3.8: g(z) = sum_j C_j(z) f_j is the Cauchy transform
/// (eq. 3.7) of the piecewise-linear boundary function with f(z_j) = f_j.
///
/// Inside the cage the logs take the principal branch (log(B_{j+1}/B_j) is the signed angle edge j
/// subtends). On the cage the values are the limits from inside (Appendix B): on an open edge the
/// ratio is a negative real and its log is ln|ratio| + i*pi; at a vertex the B log B terms vanish and
/// the two adjacent edges' logs combine into ln(|A_{j+1}|/|A_j|) + i*(2*pi - interior angle).
/// Points within 1e-12 * cage_scale of a vertex or an edge are treated as on it.
///
/// @param cage    n vertices, counter-clockwise
/// @param points  m points inside the cage or on it
/// @return        m by n complex coordinates; each row sums to 1 and reproduces its point
/// @throws InputError("", ...) naming the first point outside the cage (the Cauchy integral there
///         is not a continuation of the map inside: e.g. it sums to 0 instead of 1)
Eigen::MatrixXcd cauchy_green(const Cage& cage, const Eigen::VectorXcd& points);

/// First derivative dC_j/dz (Appendix C), so that g'(z) = sum_j C'_j(z) f_j. Defined inside and on
/// open edges (interior-side log limits); at a cage vertex it has a log singularity.
///
/// @param cage    n vertices, counter-clockwise
/// @param points  m points inside the cage or on an open edge
/// @return        m by n; rows sum to 0, and sum_j C'_j z_j = 1
/// @throws InputError("", ...) for a point outside the cage or at a cage vertex
Eigen::MatrixXcd cauchy_green_d1(const Cage& cage, const Eigen::VectorXcd& points);

/// Second derivative d^2C_j/dz^2 (eq. 3.13, Appendix D). On open edges the closed form is its own
/// limit (no logs remain); undefined at a vertex.
///
/// @return  m by n; rows sum to 0 and sum_j C''_j z_j = 0 (Theorem A3)
/// @throws InputError("", ...) for a point outside the cage or at a cage vertex
Eigen::MatrixXcd cauchy_green_d2(const Cage& cage, const Eigen::VectorXcd& points);

/// Third derivative d^3C_j/dz^3 (Appendix E), written per edge as (B_j + B_{j+1}) / (B_j B_{j+1})^2.
///
/// @return  m by n; rows sum to 0 and sum_j C'''_j z_j = 0
/// @throws InputError("", ...) for a point outside the cage or at a cage vertex
Eigen::MatrixXcd cauchy_green_d3(const Cage& cage, const Eigen::VectorXcd& points);

}  // namespace deform
