#pragma once
// The refined cage of chapter 4: the user's cage with virtual vertices added along its edges (thesis
// 4.8), and the layout of the generalized Cauchy basis on it (4.4.2): one CE per piece, one CV per
// regular vertex (virtual vertices and non-singular cage vertices), CV- and CV+ per singular vertex,
// s = 2 r + p functions.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "planar/cage.hpp"

namespace deform {

/// How the virtual vertices are placed.
struct RefineOptions {
  enum class Mode { uniform, graded, automatic };
  Mode mode = Mode::automatic;
  /// uniform spacing: about `pieces` pieces over the whole boundary, at least one per edge (0: 4 n)
  int pieces = 0;
  /// graded: geometric levels toward each corner (the piece touching a corner split `levels` times)
  int levels = 8;
  /// graded: length ratio between successive pieces toward a corner (docs/DESIGN.md section 2: ~0.35)
  double ratio = 0.35;
  /// boundary samples per piece (Gauss-Legendre nodes, strictly inside the piece)
  int samples = 8;
  /// automatic: requested boundary residual (largest error of the Dirichlet fit at the samples,
  /// relative to the data's range; it bounds the interior error by the maximum principle)
  double tolerance = 1e-6;
  /// automatic: largest number of basis functions s tried
  int max_functions = 1600;
  /// graded: the cage vertices to grade toward; empty: every singular vertex and every vertex where
  /// the boundary turns by more than 15 degrees. A caller that knows where the map is singular (a
  /// target cage: the corners whose angle the keys change) grades only there, keeping s small.
  std::vector<int> corners;
  /// conformal maps: per cage vertex, the exponent gamma > 0 of f' ~ r^gamma where a key makes f'
  /// vanish (vanishing_exponents); the antiderivative's fit weighs its samples near such a corner up
  /// (build_conformal). Empty or 0: none.
  std::vector<double> vanishing;
};

/// The refined cage and its basis layout.
struct RefinedCage {
  Eigen::VectorXcd z;         ///< r refined vertices, counter-clockwise; piece j runs z_j -> z_{j+1}
  Eigen::VectorXi original;   ///< r: index of the original cage vertex, -1 for a virtual vertex
  Eigen::VectorXi edge;       ///< r: original edge e (z_e -> z_{e+1}) that holds piece j
  Eigen::VectorXi singular;   ///< p original vertex indices, ascending
  Eigen::VectorXi vertex_of;  ///< p: refined index of singular[i]
  Eigen::VectorXi cv_minus;   ///< r: basis column of f_j^- (CV_j^-, or CV_j at a regular vertex)
  Eigen::VectorXi cv_plus;    ///< r: basis column of f_j^+ (CV_j^+, or the same CV_j)
  Eigen::VectorXi ce;         ///< r: basis column of the mid-piece value f_j^c (CE_j)
  int functions = 0;          ///< s = 2 r + p
  double scale = 1;           ///< cage_scale of the original cage (length scale of tolerances)
  bool is_singular(int j) const { return cv_minus[j] != cv_plus[j]; }
};

/// Validate a singular vertex list (a job's list is checked, with its field named, before it gets here).
///
/// @param cage      n vertices
/// @param singular  indices into cage.z (0-based, cage order)
/// @return          the indices, ascending
/// @throws InternalError for an index outside [0, n) or a repeated index
Eigen::VectorXi check_singular(const Cage& cage, const Eigen::VectorXi& singular);

/// Refine a cage with virtual vertices.
///
/// uniform: every edge split into equal pieces, about `pieces` over the whole boundary (at least one
/// per edge). graded: the same, then the piece touching each corner (a singular vertex, or a vertex
/// where the boundary turns by more than 15 degrees) split geometrically toward it: breakpoints at
/// h ratio, h ratio^2, ..., h ratio^levels from the corner (h the uniform piece length; none closer than
/// 1e-9 of the cage scale), as hp boundary
/// elements cluster their unknowns where the solution is singular (docs/DESIGN.md section 2).
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices (checked by check_singular)
/// @param mode      uniform or graded (automatic is resolved by the callers, see auto_refine.hpp)
/// @param pieces    about this many uniform pieces over the boundary (0: 4 n)
/// @param levels    graded levels per corner (ignored for uniform)
/// @param ratio     graded ratio in (0, 1)
/// @param corners   graded: the vertices to grade toward (indices outside [0, n) ignored); empty: the
///                  default corners above
/// @return          r >= n vertices and the basis layout, s = 2 r + p
/// @throws InternalError for a bad singular list (check_singular)
RefinedCage refine_cage(const Cage& cage, const Eigen::VectorXi& singular, RefineOptions::Mode mode, int pieces,
                        int levels, double ratio, const std::vector<int>& corners = {});

}  // namespace deform
