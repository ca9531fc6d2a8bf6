#pragma once
// The Riemann map of the cage interior onto the unit disk (thesis 4.10), computed through its log
// derivative so that it stays accurate where it crowds.
//
// Eq. 4.9 gives f(z) = (z - z0) exp(g(z)), g = u + i v holomorphic with u = -log|w - z0| on the
// boundary. Evaluated directly it folds triangles of long thin parts: on the horse's legs the map
// crowds, |f'| ~ 4e-8 per pixel at the hooves, so the images of neighbouring hoof vertices differ by
// ~1e-7, while g's fit has an absolute error of 1e-5..1e-3 (and f' = exp(g) (1 + (z - z0) g')
// cancels 5 digits there). Instead (the conformal method's construction, 4.3-4.8):
//  1. g as in eq. 4.9 gives the boundary's image angle arg f(w) = arg(w - z0) + v(w) (an absolute
//     error in an angle is harmless);
//  2. on the boundary, arg f'(w) = arg(i f(w)) - arg T(w) (T the cage's unit tangent; the image
//     circle is run counter-clockwise): the Dirichlet data of Im h, h = log f', on a refinement where
//     every cage vertex is singular (at a corner of interior angle alpha, f' ~ r^(pi/alpha - 1): the
//     data jumps by alpha - pi);
//  3. f = the antiderivative of exp(h): boundary anchors (refined vertices, samples) on the unit
//     circle at the angle of their image arc length int |exp(h)| ds (the samples' Gauss-Legendre
//     rule, product integration at the corners, boundary_quadrature.hpp), then inside from the
//     nearest anchor a point sees (anchored_antiderivative.hpp). An error eps in h is a relative
//     error eps in f', which cannot fold a small triangle;
//  4. normalised by a disk automorphism: f(z0) = 0, f'(z0) > 0. Reported: how far the integral of
//     f' along the boundary is from the circle (the fits' error).
// Where the map does not crowd, eq. 4.9 evaluated directly, f_direct = (z - z0) exp(g), is far more
// accurate (its error decays inward from the boundary; the square at 200 pieces: 5e-12 against
// 4e-8) and costs one product. riemann_points blends the two, f = w f_direct + (1 - w) f_log with
// w(z) = smoothstep of log(|f'(z)| d(z) / E) (riemann_blend_weight): d the distance to the
// boundary, E the larger of the two evaluations' absolute errors. Why: g's error dg is harmonic
// with |Re dg| <= eps on the boundary, so (gradient estimate on the disk of radius d about z)
// |dg'| <= 2 eps / d and f_direct's relative derivative error is |dg| + 2 eps / (|f'| d); the
// blend's own derivative error |f_direct - f_log| |grad w| <= E * 7 / (ln(100) d) (|grad log|f'|| <=
// 6 / d for a univalent map, Koebe) is below 7 / (ln(100) q) <= 5% of |f'| where the ratio q =
// |f'| d / E >= 30. So: w = 0 (the log derivative alone) for q <= 30, w = 1 (f_direct alone) for
// q >= 3000, and f_log is evaluated only where w < 1.
#include <Eigen/Core>
#include <complex>

#include "conformal/auto_refine.hpp"

namespace deform {

/// Which evaluation riemann_points uses (job field "riemann_formula"): the blend of the header
/// comment (default), eq. 4.9 evaluated directly everywhere (the thesis's formula, for reproduction:
/// one product per point, folds where the map crowds), or the log derivative alone (fold-free, its
/// interior error that of the boundary anchors).
enum class RiemannFormula { blend, direct, log_derivative };

/// The solved map: evaluate with riemann_points.
struct RiemannSolution {
  RiemannFormula formula = RiemannFormula::blend;  ///< what riemann_points evaluates
  Cage cage;                        ///< the original cage (the anchors' visibility)
  RefinedCage refined;              ///< h's refinement: every cage vertex singular
  std::complex<double> centre;
  Eigen::VectorXcd coefficients;    ///< s: h = log f' = generalized_cauchy(refined, z) * coefficients
  Eigen::VectorXcd anchor_points;   ///< a boundary points (refined vertices and samples) ...
  Eigen::VectorXd anchor_angles;    ///< ... their images' angles on the unit circle (unwrapped) ...
  Eigen::VectorXcd anchor_values;   ///< ... and the images, exp(i angle) (before the automorphism)
  std::complex<double> mobius_centre = 0;    ///< w0: f = rot (raw - w0) / (1 - conj(w0) raw) ...
  std::complex<double> mobius_rotation = 1;  ///< rot, |rot| = 1 (raw: anchor value + segment integral)
  RefinementReport report;          ///< step 1: the fit of u = -log|w - z0| (eq. 4.9)
  RefinedCage direct_refined;          ///< eq. 4.9's refinement (step 1) ...
  Eigen::VectorXcd direct_coefficients;  ///< ... and g = generalized_cauchy(direct_refined, z) * these,
                                         ///< Im g(z0) = 0: f_direct = (z - z0) exp(g)
  double direct_error = 0;          ///< eps: max |Re g - u| at step 1's samples (absolute)
  RefinementReport derivative_report;  ///< step 2: the fit of arg f'
  double boundary_modulus_error = 0;   ///< max ||F| - 1| of the integrated derivative's boundary F
                                       ///< (the anchors are placed on the circle; this is how far
                                       ///< the integral of f' along the boundary is from it)
};

/// Solve for the Riemann map with f(centre) = 0 and f'(centre) real positive.
///
/// @param cage    n vertices, counter-clockwise
/// @param centre  z0, strictly inside the cage
/// @param opt     refinement of both fits (automatic: each chosen by its own boundary residual)
/// @throws InternalError if the centre is not strictly_inside the cage (callers check the job's
///         centre, naming its field, before they solve)
RiemannSolution solve_riemann(const Cage& cage, std::complex<double> centre, const RefineOptions& opt);

/// f at m points inside the cage or on it (on the boundary |f| = 1 up to the fits' residuals):
/// w f_direct + (1 - w) f_log, w = riemann_blend_weight (f_log evaluated only where w < 1).
/// A point's value depends on that point alone (not on the others evaluated with it).
///
/// @param sol     solve_riemann's solution (sol.cage set)
/// @param points  m points
/// @return        m values in the closed unit disk (up to the residuals)
/// @throws InputError("", ...) naming the first point outside the cage
Eigen::VectorXcd riemann_points(const RiemannSolution& sol, const Eigen::VectorXcd& points);

/// The blend weight w in [0, 1] of eq. 4.9's direct evaluation at m points (1: f_direct alone, 0:
/// the log derivative alone; the rule in the header comment). 0 on the boundary.
///
/// @param sol     solve_riemann's solution
/// @param points  m points inside the cage or on it
/// @return        m weights
Eigen::VectorXd riemann_blend_weight(const RiemannSolution& sol, const Eigen::VectorXcd& points);

/// The map from its log derivative alone (f_log, w = 0 everywhere): the fold-free reference.
Eigen::VectorXcd riemann_points_log_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points);

/// f'(z) of the log-derivative map at m points inside the cage or on it: exp(h) times the
/// automorphism's derivative at the raw image (the Newton step of riemann_inverse). Where the blend
/// uses eq. 4.9 it is f' of that map to the blend's derivative error (5%, riemann_map.hpp).
Eigen::VectorXcd riemann_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points);

/// |f'| = |exp(h)| at m points inside the cage or on it (the crowding: how small the map gets).
Eigen::VectorXd riemann_derivative_modulus(const RiemannSolution& sol, const Eigen::VectorXcd& points);

}  // namespace deform
