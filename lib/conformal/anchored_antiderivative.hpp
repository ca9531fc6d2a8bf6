#pragma once
// The antiderivative f of f' = exp(h) at arbitrary points, with the *relative* accuracy of f' kept in
// the differences of f (used by the Riemann map, riemann_map.hpp). f is known at anchor points on the
// boundary (integrated along it); a point takes the nearest anchor it sees along a straight segment
// inside the cage and adds the segment's integral of exp(h) by adaptive Gauss-Legendre quadrature.
// h = C(z) c is the Cauchy transform of a piecewise polynomial, exactly holomorphic inside, so
// exp(h) is too and the segment integrals are path independent up to quadrature error: neighbouring
// points' images differ by about f' times their distance, with the quadrature's relative error
// (1e-10), whatever the magnitude of f'. A fit of f's values by C d instead (the conformal method's
// boundary_integral) has an absolute error, which where the map crowds (|f'| ~ 1e-8 at the horse's
// hooves) is larger than the images' spacing: its triangles fold.
#include <Eigen/Core>

#include "conformal/refined_cage.hpp"

namespace deform {

/// f = anchor value + int exp(h) from the nearest visible anchor, at every point.
///
/// @param cage            the original cage, n vertices (visibility of the segments)
/// @param rc              the refined cage of h's coordinates
/// @param log_derivative  s coefficients of h = generalized_cauchy(rc, z) * log_derivative
/// @param anchor_points   a points on the boundary where f is known
/// @param anchor_values   a values of f there
/// @param points          m points inside the cage or on it
/// @return                m values of f; a point at an anchor takes its value
/// @throws InputError("", ...) naming the first point outside the cage; RuntimeFailure if a point
///         sees no anchor (not for a simple polygon: the nearest boundary point is always seen)
Eigen::VectorXcd anchored_antiderivative(const Cage& cage, const RefinedCage& rc, const Eigen::VectorXcd& log_derivative,
                                         const Eigen::VectorXcd& anchor_points, const Eigen::VectorXcd& anchor_values,
                                         const Eigen::VectorXcd& points);

/// int_a^b exp(h(z)) dz along the segment (modulus: int_a^b |exp(h(z))| |dz|, the image's arc
/// length), h = generalized_cauchy(rc, z) * log_derivative, by the adaptive Gauss-Legendre rule of
/// anchored_antiderivative (relative accuracy ~1e-10, also where exp(h) ~ r^gamma at a corner end).
///
/// @param a, b  ends; the segment inside the cage or on its boundary
/// @return      the integral (real for modulus)
std::complex<double> integrate_exp_segment(const RefinedCage& rc, const Eigen::VectorXcd& log_derivative,
                                           std::complex<double> a, std::complex<double> b, bool modulus = false);

/// True if the closed segment a -> b lies inside the cage or on its boundary: it crosses no edge,
/// passes through no cage vertex strictly between its ends, and its midpoint is inside (a chord
/// between two boundary points outside the cage crosses nothing).
bool segment_inside_cage(const Cage& cage, std::complex<double> a, std::complex<double> b);

}  // namespace deform
