#include "skinning/conditioning.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <limits>

#include "skinning/dirichlet_reduction.hpp"

namespace deform {
namespace {
// Shift-invert operator y = (A - sigma I)^{-1} x backed by SimplicialLDLT; Spectra's own
// SparseSymShiftSolve uses SparseLU, several times slower on Laplacians.
class LdltShiftSolve {
 public:
  using Scalar = double;
  explicit LdltShiftSolve(const Eigen::SparseMatrix<double>& A) : A_(A) {}
  Eigen::Index rows() const { return A_.rows(); }
  Eigen::Index cols() const { return A_.cols(); }
  void set_shift(const double& sigma) {
    Eigen::SparseMatrix<double> I(A_.rows(), A_.cols());
    I.setIdentity();
    ldlt_.compute(A_ - sigma * I);
    ok_ = ldlt_.info() == Eigen::Success;
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> xin(x, A_.rows());
    Eigen::Map<Eigen::VectorXd> yout(y, A_.rows());
    yout = ldlt_.solve(xin);
  }
  bool ok() const { return ok_; }

 private:
  const Eigen::SparseMatrix<double>& A_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  bool ok_ = false;
};
}  // namespace

Conditioning reduced_laplacian_conditioning(const Eigen::SparseMatrix<double>& L, const std::vector<int>& dirichlet) {
  const int nv = static_cast<int>(L.rows());
  std::vector<int> fixed;  // indices outside the matrix fix nothing
  for (int v : dirichlet)
    if (v >= 0 && v < nv) fixed.push_back(v);
  const Eigen::SparseMatrix<double> A = dirichlet_blocks(L, dirichlet_split(nv, fixed)).Lff;
  const int n = static_cast<int>(A.rows());
  Conditioning c;
  if (n == 0) return c;
  if (n < 3) {  // Lanczos needs ncv > nev; a tiny system is solved densely
    const Eigen::MatrixXd dense = A;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(dense);
    c.lambda_min = es.eigenvalues()(0);
    c.lambda_max = es.eigenvalues()(n - 1);
    c.converged = true;
  } else {
    const int ncv = std::min(n, 20);
    Spectra::SparseSymMatProd<double> prod(A);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> big(prod, 1, ncv);
    big.init();
    big.compute(Spectra::SortRule::LargestAlge, 1000, 1e-8);
    const bool big_ok = big.info() == Spectra::CompInfo::Successful;
    if (big_ok) c.lambda_max = big.eigenvalues()(0);
    LdltShiftSolve inv(A);
    // Shift-invert at sigma = 0: the largest eigenvalue of A^{-1} is 1 / lambda_min.
    Spectra::SymEigsShiftSolver<LdltShiftSolve> small(inv, 1, ncv, 0.0);
    small.init();
    bool small_ok = false;
    if (inv.ok()) {
      small.compute(Spectra::SortRule::LargestMagn, 1000, 1e-8);
      small_ok = small.info() == Spectra::CompInfo::Successful;
      if (small_ok) c.lambda_min = small.eigenvalues()(0);
    }
    c.converged = big_ok && small_ok;
    if (!inv.ok()) c.lambda_min = 0;
  }
  c.ratio = c.lambda_min > 0 ? c.lambda_max / c.lambda_min : std::numeric_limits<double>::infinity();
  return c;
}

}  // namespace deform
