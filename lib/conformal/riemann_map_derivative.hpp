#pragma once
// f'(z) of the Riemann map exactly as riemann_points evaluates it (thesis 4.10, eq. 4.9), for
// `deform export derivative`, the job's chain rule through riemann_inverse and the tests.
//
// Per RiemannFormula (riemann_map.hpp):
//  - direct: f_direct = (z - z0) exp(g) (eq. 4.9), so f_direct' = exp(g) (1 + (z - z0) g'), g' from
//    the first-derivative generalized Cauchy coordinates (Appendix G) of g's own coefficients;
//  - log_derivative: f_log = m(raw), raw the antiderivative of exp(h) from an anchor, m the disk
//    automorphism, so f_log' = m'(raw) exp(h) (riemann_derivative);
//  - blend: f = w f_direct + (1 - w) f_log, and f' here is w f_direct' + (1 - w) f_log'. Where w is 0
//    or 1 (all points but a band between q = |f'| d / E = 30 and 3000, riemann_map.hpp) that is the
//    derivative of the map; inside the band the map is no exact holomorphic function (w is real) and
//    its z-derivative has the further term (f_direct - f_log) dw/dz, below 5% of |f'| by the bound
//    of riemann_map.hpp (and in practice far below: the two evaluations agree to their errors E).
#include <Eigen/Core>

#include "conformal/riemann_map.hpp"

namespace deform {

/// f'(z) of the map riemann_points evaluates, at m points strictly inside the cage (off its
/// vertices, where f' vanishes or blows up at a corner).
///
/// @param sol     solve_riemann's solution (normalised or not; sol.formula says which map)
/// @param points  m points inside the cage
/// @return        m values f'(z)
/// @throws InputError("", ...) naming the first point outside the cage
Eigen::VectorXcd riemann_map_derivative(const RiemannSolution& sol, const Eigen::VectorXcd& points);

}  // namespace deform
