#pragma once
// Choosing the refinement by the residual it reaches (docs/DESIGN.md section 2): corners limit accuracy,
// geometric grading toward them helps singular problems (L-shape Dirichlet: 2.5e-4 uniform vs 5e-8
// graded) but can stall on smooth ones (Riemann map of the square), so the automatic mode tries both
// families at growing sizes and keeps the smallest basis that meets the requested tolerance.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "conformal/boundary_quadrature.hpp"
#include "conformal/least_squares.hpp"
#include "conformal/refined_cage.hpp"

namespace deform {

/// What refinement was used and the boundary residual it reached.
struct RefinementReport {
  std::string mode;        ///< "uniform" or "graded"
  int pieces = 0;          ///< uniform pieces requested over the boundary
  int levels = 0;          ///< graded levels per corner (0 for uniform)
  int r = 0, p = 0, s = 0, k = 0;  ///< refined vertices, singular vertices, functions, samples
  double residual = 0;     ///< largest relative boundary error of the Dirichlet fit (boundary_residual)
  double tolerance = 0;    ///< requested (automatic mode), 0 otherwise
  bool met = true;         ///< residual <= tolerance (always true outside automatic mode)
  std::string tried;       ///< automatic: "mode pieces levels s residual; ..." of every candidate
};

/// A Dirichlet system on one refinement: the refined cage, its samples, the coordinates at them, the
/// factored system (4.6), and the solution for the problem's data.
struct BoundarySystem {
  RefinedCage refined;
  BoundaryQuadrature samples;
  Eigen::MatrixXcd coords;     ///< k by s generalized Cauchy coordinates at the samples
  HilbertSystem hilbert;
  Eigen::MatrixXd data;        ///< k by q boundary data
  Eigen::MatrixXcd solution;   ///< s by q Hilbert coefficients
  RefinementReport report;
};

/// Boundary data of a problem on a given refinement: k by q real values at the samples.
using BoundaryData = std::function<Eigen::MatrixXd(const RefinedCage&, const BoundaryQuadrature&)>;

/// Build and solve the Dirichlet system, with the refinement `opt` asks for.
///
/// Automatic mode: four families of candidates, uniform and graded with 4, 8 and 12 levels, each at
/// 1, 2, 4, ..., 64 n pieces (those with s <= opt.max_functions), are solved in order of increasing
/// s (ties: fewer pieces first) until one meets opt.tolerance; that one is returned, else the
/// lowest residual solved. A family stops (its larger candidates are listed in `tried` as "skipped"
/// with the reason) when
///  1. grading deeper does not pay: at equal pieces its residual is not 1.25 times smaller than that
///     of the family with 4 levels fewer (uniform for 4 levels) -- grading stalls on smooth problems;
///  2. its convergence cannot reach the tolerance: from its fourth candidate on, once its gain per
///     doubling of pieces g (previous residual / this one) no longer grows, residual g^-d at its
///     largest candidate (d doublings away) exceeds 2 * opt.tolerance.
/// The rule depends on the residuals only, so the choice is as deterministic as they are. When the
/// tolerance is out of reach this returns before the largest candidates (report.met = false): on the
/// sinusoidal bar at 1e-6, uniform 272 pieces (s = 598, 1.3e-5) instead of 544 (s = 1126, 7.5e-6).
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices
/// @param opt       refinement options
/// @param data      the problem's boundary data on a refinement
/// @throws InternalError for a bad singular list (check_singular)
BoundarySystem build_boundary_system(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt,
                                     const BoundaryData& data);

/// The size of the largest refinement build_boundary_system may solve: what its memory grows with.
struct RefinementSize {
  int s = 0;               ///< functions of the largest refinement
  double k = 0;            ///< its boundary samples (refined vertices times opt.samples)
  int smallest = 0;        ///< automatic: s of the smallest candidate (the uniform one of n pieces)
  bool within_max = true;  ///< automatic: some candidate has s <= opt.max_functions (else the
                           ///< smallest is solved anyway, past the limit)
};

/// The largest refinement build_boundary_system solves for `opt`: in automatic mode its largest
/// candidate (the smallest one when none is within opt.max_functions), else the one asked for. Costs
/// the refined cages only (no coordinates), so a job can be checked before it is precomputed.
///
/// @param cage      n vertices, counter-clockwise
/// @param singular  p singular vertex indices (checked by check_singular)
RefinementSize largest_refinement(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt);

/// Peak bytes of build_boundary_system on a refinement of k samples and s functions: six k by s
/// complex matrices at once (the coordinates at the samples, the least-squares matrix of 4.6, the QR's
/// working copy and the factors kept, and in automatic mode the best candidate's coordinates and
/// factors, held while the next one is solved).
double boundary_system_bytes(const RefinementSize& size);

}  // namespace deform
