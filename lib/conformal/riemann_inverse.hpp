#pragma once
// The inverse of the Riemann map (thesis 4.10): the unit disk back onto the cage's shape, and with it
// the conformal map of one shape onto another (A onto the disk, the disk onto B by B's inverse).
//
// f is holomorphic and univalent with f' known (riemann_derivative), so w = f(z) is solved for z by
// Newton's method, z <- z - (f(z) - w) / f'(z), from a start found in a table: the forward images of
// a triangulation of the shape (no triangle folds, riemann_map.hpp), the start the barycentric
// interpolation of the triangle whose image holds w. The step uses the log derivative's f', which
// is the blend's to 5% (riemann_map.hpp): the iteration contracts by that factor at least, and its
// fixed point is the exact root of the f riemann_points evaluates. A step that would leave the cage
// is halved. On the circle (|w| = 1) the boundary is searched instead: its image runs round the
// circle monotonically (the anchors' angles), so regula falsi (Illinois) along the boundary piece
// between the two anchors whose angles bracket arg w finds the point.
#include <Eigen/Core>
#include <complex>
#include <vector>

#include "conformal/riemann_map.hpp"

namespace deform {

/// Rotate the disk so that a boundary point maps to 1: f <- conj(f(b)) f / |f(b)| (job field
/// "normalise": {"boundary_point": [x, y]}): f(b) = 1 to rounding as riemann_points evaluates it
/// (the boundary's log-derivative value), the exact map's f(b) within the anchors' angle error
/// (~10 boundary_modulus_error). f(z0) = 0 and |f| on the boundary are unchanged; f'(z0)
/// is no longer real positive (it turns by the same angle).
///
/// @param sol  solve_riemann's solution, changed in place (its automorphism's rotation and eq. 4.9's
///             coefficients, whose constant term turns f_direct by the same angle)
/// @param b    a point on the cage boundary (callers project the job's point onto it first)
void normalise_riemann(RiemannSolution& sol, std::complex<double> b);

/// The starting table: a triangulation of the shape and its images, bucketed on a grid over the disk.
struct RiemannInverseTable {
  Eigen::VectorXcd z;       ///< v mesh vertices in the shape
  Eigen::VectorXcd f;       ///< v images, riemann_points(sol, z)
  Eigen::MatrixXi F;        ///< t by 3 triangles (indices into z)
  int grid = 0;             ///< cells per side over [-1, 1]^2
  std::vector<std::vector<int>> cells;  ///< grid^2 lists of the triangles whose image box meets the cell
};

/// Build the table (one forward evaluation of a triangulation of the cage).
///
/// @param sol              solve_riemann's solution (normalised or not: the table uses its f)
/// @param max_edge_length  the triangulation's edge length in cage units, > 0 (its cost: cage area /
///                         max_edge_length^2 forward evaluations)
RiemannInverseTable riemann_inverse_table(const RiemannSolution& sol, double max_edge_length);

/// z with f(z) = w at m points of the closed unit disk.
///
/// @param sol    the solution the table was built from
/// @param table  riemann_inverse_table(sol, ...)
/// @param w      m points with |w| <= 1 (+ 1e-9: a point on the circle up to rounding)
/// @return       m points inside the cage or on it (on it for |w| >= 1 - 1e-13); each depends on
///               its own w alone
/// @throws InputError("", ...) naming the first point outside the closed disk or not finite
Eigen::VectorXcd riemann_inverse(const RiemannSolution& sol, const RiemannInverseTable& table, const Eigen::VectorXcd& w);

}  // namespace deform
