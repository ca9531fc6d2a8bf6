#pragma once
// The Poisson stitcher's factorization by CHOLMOD's supernodal Cholesky (faster than Eigen's
// SimplicialLDLT on large meshes, docs/PERFORMANCE.md "Skeletal precompute from 26k to 2M"),
// handed back in the same plain LDL^T arrays as SimplicialLDLT's so that the per-frame solve and
// the stage cache do not depend on which backend factored.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace deform {

/// P A P^T = L D L^T with unit lower L, as plain arrays (the PoissonFactor fields of the same names).
struct LdltArrays {
  Eigen::VectorXi perm;  ///< n: P as indices, row i of A goes to perm(i)
  Eigen::VectorXi lcol;  ///< n+1: column starts of the strictly lower part of L
  Eigen::VectorXi lrow;  ///< #nnz: row of each entry (greater than its column)
  Eigen::VectorXd lval;  ///< #nnz: value of each entry
  Eigen::VectorXd dinv;  ///< n: 1 / D
};

/// Factor a symmetric positive definite matrix with CHOLMOD: fill-reducing ordering (CHOLMOD's
/// default: the better of AMD and METIS), supernodal L L^T, read out as unit-lower L and D
/// (L_ij / L_jj, L_jj^2). Single-threaded where it can be pinned (OpenBLAS, BLIS),
/// so the factor does not depend on the machine's thread count.
///
/// @param A        n by n, symmetric (both triangles stored; the lower one is read), positive definite
/// @param purpose  what the system is, for error messages ("Poisson stitching", "influence fields")
/// @return         the factor in the stitcher's convention
/// @throws RuntimeFailure if CHOLMOD fails (out of memory, A not positive definite)
LdltArrays cholmod_ldlt(const Eigen::SparseMatrix<double>& A, const char* purpose = "Poisson stitching");

/// Solve A X = B with the factor of A: X = P^T L^-T D^-1 L^-1 P B, column by column.
///
/// @param f  the factor of the n by n matrix A (cholmod_ldlt)
/// @param B  n by k right-hand sides
/// @return   n by k solutions
Eigen::MatrixXd ldlt_solve(const LdltArrays& f, const Eigen::MatrixXd& B);

}  // namespace deform
