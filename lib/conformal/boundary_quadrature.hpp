#pragma once
// Boundary samples of the least-squares systems (thesis 4.5, 4.6, 4.8): Gauss-Legendre nodes strictly
// inside every piece of the refined cage (never at a vertex, where the discontinuous coordinates and
// every derivative have log singularities, docs/DESIGN.md section 2), weighted by the arc length they stand
// for, so the sums approximate the boundary integral (4.5) even where graded pieces are tiny.
#include <Eigen/Core>
#include <vector>

#include "conformal/refined_cage.hpp"

namespace deform {

struct BoundaryQuadrature {
  Eigen::VectorXcd w;       ///< k sample points
  Eigen::VectorXd weight;   ///< k arc-length quadrature weights (sum = perimeter)
  Eigen::VectorXi piece;    ///< k refined piece indices j (piece j runs z_j -> z_{j+1})
  Eigen::VectorXd t;        ///< k parameters in (0, 1) on the piece
};

/// Gauss-Legendre nodes and weights on (0, 1), ascending, by Newton's iteration on P_n.
///
/// @param n  nodes, >= 1
/// @param x  receives n nodes
/// @param w  receives n weights (sum 1)
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w);

/// Gauss-Legendre samples, `per_piece` on every piece of the refined cage.
///
/// @param rc         refined cage, r pieces
/// @param per_piece  nodes per piece, >= 1
/// @return           k = r * per_piece samples, in boundary order
BoundaryQuadrature sample_pieces(const RefinedCage& rc, int per_piece);

/// Arc-length position of every sample from refined vertex 0 (k), and of every refined vertex (r + 1,
/// the last one the perimeter).
Eigen::VectorXd vertex_arclength(const RefinedCage& rc);

/// The sampling matrix S of 4.8: theta at the samples is S theta, theta linear in arc length between
/// consecutive singular vertices, from theta^+ of one to theta^- of the next.
///
/// @param rc  refined cage with p >= 1 singular vertices
/// @param q   k samples
/// @return    k by 2p; column 2i is theta^- of singular vertex i, column 2i+1 its theta^+; rows sum to 1
Eigen::MatrixXd theta_sampling(const RefinedCage& rc, const BoundaryQuadrature& q);

/// Piecewise-linear hat functions of the original cage vertices at the samples (the boundary data of
/// harmonic coordinates, 4.9).
///
/// @param cage  the original cage, n vertices
/// @param rc    its refinement
/// @param q     k samples
/// @return      k by n; rows sum to 1, and reproduce the boundary point: row * cage.z = w
Eigen::MatrixXd hat_sampling(const Cage& cage, const RefinedCage& rc, const BoundaryQuadrature& q);

}  // namespace deform

namespace deform {

/// Integration matrix of the Gauss-Legendre rule of sample_pieces on one piece: W(i, g) =
/// int_0^{x_i} l_g(t) dt, l_g the Lagrange polynomial of node g (through the Legendre basis, whose
/// Gauss-Legendre Vandermonde matrix is inverted exactly by its transpose and the weights).
///
/// @param per_piece  nodes per piece
/// @return           per_piece by per_piece
Eigen::MatrixXd gauss_integration(int per_piece);

/// Values of a function along the boundary from its derivative at the samples: f(w_l) = int f'(w) dw
/// from refined vertex 0, piece by piece with the integration matrix (exact for polynomial f' of degree
/// < per_piece in each piece). The closure error of the loop (zero for an exact holomorphic f') is
/// removed in proportion to arc length.
///
/// At a corner whose angle the map changes, f' is not polynomial but a power: f' ~ |w - z_j|^gamma_j
/// (gamma = beta / alpha - 1 for a corner of interior angle alpha mapped to beta, thesis 4.3.1). A
/// polynomial rule on the piece touching it is then badly wrong (measured on the bar-to-triangle
/// apex, gamma = -0.64: 12% of that piece's integral, a closure error of 1% of the perimeter that
/// the fit then spread over the whole boundary as a tilt of every edge). Given the exponents, such a
/// piece is integrated by product integration instead: f' = omega h with the weight omega(t) =
/// t^gamma_a (1 - t)^gamma_b integrated exactly (to rounding) and h = f' / omega interpolated by the
/// polynomial through the samples.
///
/// @param rc        refined cage
/// @param q         samples (per_piece = q.w.size() / r per piece, in piece order)
/// @param W         gauss_integration(per_piece)
/// @param fprime    k derivative values at the samples
/// @param exponent  r exponents gamma_j of f' at the refined vertices (> -1; 0 where f' is regular),
///                  or empty (all regular)
/// @return          k values
Eigen::VectorXcd integrate_along_boundary(const RefinedCage& rc, const BoundaryQuadrature& q, const Eigen::MatrixXd& W,
                                         const Eigen::VectorXcd& fprime,
                                         const Eigen::VectorXd& exponent = Eigen::VectorXd());

/// Integration matrix of a piece with the singular weight omega(t) = t^ga (1 - t)^gb (ga, gb > -1):
/// M(i, g) = int_0^{x_i} omega(t) l_g(t) dt for i < per_piece, and row per_piece the integral to 1;
/// l_g the Lagrange polynomials of the Gauss-Legendre nodes x of sample_pieces. Composite
/// Gauss-Legendre graded geometrically toward a singular end (down to 2^-60 of the piece, the rest
/// in closed form), so exact to rounding for a polynomial h.
///
/// @param per_piece  nodes per piece
/// @param ga, gb     exponents at the piece's start and end
/// @return           (per_piece + 1) by per_piece
Eigen::MatrixXd singular_integration(int per_piece, double ga, double gb);

}  // namespace deform
