#pragma once
// Condition estimate of a Dirichlet-constrained cotangent Laplacian for `deform validate`
// (docs/DESIGN.md section 6): refuse a degenerate mesh before a farm spends hours on it.
#include <Eigen/SparseCore>
#include <vector>

namespace deform {

/// Warn above this ratio lambda_max / lambda_min. LDLT's relative error grows like
/// ratio * 1e-16; at 1e10 the solve keeps about 6 significant digits, which is the most a mesh
/// output written with %.9g can lose unseen. Well-shaped meshes of 10^4-10^5 vertices measure
/// 10^4-10^7 (the human: see the benchmark), so 1e10 flags needle faces, not size.
constexpr double kConditionWarning = 1e10;

/// Above this many free vertices `deform validate` skips the estimate and says so: its shift-invert
/// step factors the whole reduced Laplacian, which costs as much as a run's precompute (minutes at
/// 2M vertices, docs/PERFORMANCE_HISTORY.md, "Conditioning estimate"), while validate should answer
/// in seconds.
constexpr long kConditioningMaxVertices = 250000;

/// Extreme eigenvalues of a reduced Laplacian.
struct Conditioning {
  double lambda_min = 0, lambda_max = 0, ratio = 0;
  bool converged = false;  ///< false if Spectra did not converge (the figures are then estimates)
};

/// Extreme eigenvalues of L restricted to the free vertices (rows and columns of `dirichlet`
/// removed): lambda_max by Lanczos (Spectra SymEigsSolver), lambda_min by shift-invert Lanczos at 0
/// with a SimplicialLDLT factor (SymEigsShiftSolver).
///
/// @param L          #V by #V symmetric positive semi-definite Laplacian (cotangent_laplacian)
/// @param dirichlet  vertices removed (handles, or pins); must make the rest positive definite
/// @return           lambda_min, lambda_max, ratio; ratio = inf if the reduced matrix is singular
Conditioning reduced_laplacian_conditioning(const Eigen::SparseMatrix<double>& L, const std::vector<int>& dirichlet);

}  // namespace deform
