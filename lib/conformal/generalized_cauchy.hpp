#pragma once
// Generalized Cauchy coordinates (thesis 4.4.2): the Cauchy transform (eq. 4.3) of a boundary function
// that is quadratic on each piece of the refined cage and may jump at the singular vertices; their
// interior-side limits on the cage (Appendix F) and their first complex derivatives (Appendix G).
#include <Eigen/Core>

#include "conformal/refined_cage.hpp"

namespace deform {

/// Generalized Cauchy coordinates: g(z) = sum_c K(z, c) f_c is the Cauchy transform of the function
/// with values f^+_j, f^c_j, f^-_{j+1} at the start, middle and end of piece j (basis columns
/// rc.cv_plus[j], rc.ce[j], rc.cv_minus[j+1]; at a regular vertex f^- = f^+ share one column CV_j).
///
/// Per piece, with tau = (z - z_j)/(z_{j+1} - z_j) and lambda = log(B_{j+1}/B_j), the three
/// Lagrange-basis integrals are L(tau) lambda + (polynomial), which are the closed forms of 4.4.2
/// (CV^+, CE, CV^-). Inside: principal branch (lambda's imaginary part is the angle the piece
/// subtends). On an open piece: the interior-side limit ln((1 - tau)/tau) + i pi (Appendix F). At a
/// regular (virtual or non-singular) vertex the two logarithms combine into
/// ln(|A_{j+1}|/|A_j|) + i (2 pi - interior angle). At a singular vertex CV^- and CV^+ have no limit
/// (log singularity): such a point is evaluated just inside, 1e-8 of the shorter adjacent piece along
/// the interior bisector. Points within 1e-12 * cage scale of a vertex or piece count as on it.
///
/// @param rc      refined cage, s = rc.functions
/// @param points  m points inside the cage or on it
/// @return        m by s; rows sum to 1 (constant reproduction) and reproduce z and z^2
/// @throws InputError("", ...) naming the first point outside the cage
Eigen::MatrixXcd generalized_cauchy(const RefinedCage& rc, const Eigen::VectorXcd& points);

/// First complex derivative of the generalized Cauchy coordinates (Appendix G): g'(z) = sum_c D(z, c) f_c.
/// Defined inside and on open pieces; at every refined vertex (virtual ones included) the derivative
/// has a logarithmic singularity, so a point there is evaluated just inside, 1e-6 of the shorter
/// adjacent piece along the bisector.
///
/// @param rc      refined cage
/// @param points  m points inside the cage or on it
/// @return        m by s; rows sum to 0, and reproduce d/dz of z and z^2
/// @throws InputError("", ...) naming the first point outside the cage
Eigen::MatrixXcd generalized_cauchy_d1(const RefinedCage& rc, const Eigen::VectorXcd& points);

}  // namespace deform
