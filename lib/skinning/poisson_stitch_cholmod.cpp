#include "skinning/poisson_stitch_cholmod.hpp"

#include <cholmod.h>
#include <dlfcn.h>

#include <string>

#include "core/error.hpp"
#include "skinning/ldlt_substitute.hpp"

namespace deform {
namespace {

/// Multithreaded BLAS (a user's OpenBLAS or BLIS behind Debian's libblas.so.3 alternative) may sum
/// the supernodes' dense updates in an order that depends on its thread count: pin it to one
/// thread, found at run time because the reference BLAS (Debian's default) has no such function.
void pin_blas_to_one_thread() {
  using SetThreads = void (*)(int);
  for (const char* name : {"openblas_set_num_threads", "bli_thread_set_num_threads"})
    if (auto* set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, name))) set(1);
}

/// cholmod_start/finish around one factorization; errors are read from status, not printed.
struct CholmodSession {
  cholmod_common c;
  CholmodSession() {
    cholmod_start(&c);
    c.print = 0;                      // no messages on stdout; failures are thrown below
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_asis = 1;                 // conversion done explicitly after the factorization
  }
  ~CholmodSession() { cholmod_finish(&c); }
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;
};

[[noreturn]] void fail(const char* purpose, const std::string& what, const cholmod_common& c) {
  std::string why = c.status == CHOLMOD_OUT_OF_MEMORY ? "out of memory"
                    : c.status == CHOLMOD_NOT_POSDEF   ? "the matrix is not positive definite"
                                                       : "CHOLMOD status " + std::to_string(c.status);
  throw RuntimeFailure(std::string(purpose) + ": the constrained Laplacian could not be factored (CHOLMOD " + what + ": " +
                       why + ")");
}

/// A view of Eigen's compressed columns (no copy; CHOLMOD's analysis and factorization only read
/// it); stype -1: CHOLMOD reads the lower triangle.
cholmod_sparse lower_triangle_view(const Eigen::SparseMatrix<double>& A) {
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<size_t>(A.rows());
  a.nzmax = static_cast<size_t>(A.nonZeros());
  a.p = const_cast<int*>(A.outerIndexPtr());
  a.i = const_cast<int*>(A.innerIndexPtr());
  a.x = const_cast<double*>(A.valuePtr());
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

/// The supernodal L L^T of `a`, owned by the caller (cholmod_free_factor); throws if CHOLMOD fails.
cholmod_factor* supernodal_factor(cholmod_sparse& a, CholmodSession& s, const char* purpose) {
  cholmod_factor* L = cholmod_analyze(&a, &s.c);
  if (!L) fail(purpose, "analysis", s.c);
  if (!cholmod_factorize(&a, L, &s.c) || s.c.status != CHOLMOD_OK || L->minor < L->n) {
    const cholmod_common c = s.c;
    cholmod_free_factor(&L, &s.c);
    fail(purpose, "factorization", c);
  }
  if (!L->is_super || !L->is_ll || L->itype != CHOLMOD_INT) {
    const cholmod_common c = s.c;
    cholmod_free_factor(&L, &s.c);
    fail(purpose, "factorization (not a supernodal L L^T)", c);
  }
  return L;
}

/// The supernodal L L^T read straight into unit-lower L and D (L = L_unit diag(sqrt(d)): d_j =
/// L_jj^2, L_unit(i, j) = L_ij / L_jj) in one pass; cholmod_change_factor would build a second
/// full copy first (docs/PERFORMANCE_HISTORY.md, "The stitcher with each backend"). Supernode k
/// holds columns super[k] .. super[k+1]-1 as a
/// dense column-major block of nsrow rows (row indices Ls[pi[k]..]); its first nscol rows are those
/// columns themselves. Exact zeros of relaxed supernodes are left out.
///
/// @param positive  out: whether every pivot L_jj is positive
LdltArrays unit_lower_arrays(const cholmod_factor& L, int n, bool& positive) {
  const int* super = static_cast<const int*>(L.super);
  const int* pi = static_cast<const int*>(L.pi);
  const int* px = static_cast<const int*>(L.px);
  const int* Ls = static_cast<const int*>(L.s);
  const double* Lx = static_cast<const double*>(L.x);
  const long nsuper = static_cast<long>(L.nsuper);
  LdltArrays f;
  f.lcol.resize(n + 1);
  f.lcol(0) = 0;
  f.dinv.resize(n);
  long nnz = 0;
  for (long k = 0; k < nsuper; ++k) {
    const int nscol = super[k + 1] - super[k], nsrow = pi[k + 1] - pi[k];
    for (int c = 0; c < nscol; ++c)
      for (int r = c + 1; r < nsrow; ++r) nnz += Lx[px[k] + static_cast<long>(c) * nsrow + r] != 0.0;
  }
  f.lrow.resize(nnz);
  f.lval.resize(nnz);
  long e = 0;
  positive = true;
  for (long k = 0; k < nsuper; ++k) {
    const int nscol = super[k + 1] - super[k], nsrow = pi[k + 1] - pi[k];
    for (int c = 0; c < nscol; ++c) {
      const int j = super[k] + c;
      const double* col = Lx + px[k] + static_cast<long>(c) * nsrow;
      const double ljj = col[c];
      positive = positive && ljj > 0;
      f.dinv(j) = 1.0 / (ljj * ljj);
      for (int r = c + 1; r < nsrow; ++r)
        if (col[r] != 0.0) {
          f.lrow(e) = Ls[pi[k] + r];
          f.lval(e) = col[r] / ljj;
          ++e;
        }
      f.lcol(j + 1) = static_cast<int>(e);
    }
  }
  const int* Perm = static_cast<const int*>(L.Perm);
  // CHOLMOD factors A(Perm, Perm): row Perm[k] of A is row k of the permuted system, so the
  // stitcher's perm (row i goes to perm(i)) is Perm's inverse.
  f.perm.resize(n);
  for (int r = 0; r < n; ++r) f.perm(Perm[r]) = r;
  return f;
}

}  // namespace

LdltArrays cholmod_ldlt(const Eigen::SparseMatrix<double>& A_in, const char* purpose) {
  pin_blas_to_one_thread();
  Eigen::SparseMatrix<double> copy;  // only if A_in has gaps between its columns
  if (!A_in.isCompressed()) {
    copy = A_in;
    copy.makeCompressed();
  }
  const Eigen::SparseMatrix<double>& A = A_in.isCompressed() ? A_in : copy;
  const int n = static_cast<int>(A.rows());
  CholmodSession s;
  cholmod_sparse a = lower_triangle_view(A);
  cholmod_factor* L = supernodal_factor(a, s, purpose);
  bool positive = true;
  LdltArrays f = unit_lower_arrays(*L, n, positive);
  cholmod_free_factor(&L, &s.c);
  if (!positive || !f.dinv.allFinite())
    throw RuntimeFailure(std::string(purpose) + ": CHOLMOD's factor has a non-positive or non-finite diagonal");
  return f;
}

Eigen::MatrixXd ldlt_solve(const LdltArrays& f, const Eigen::MatrixXd& B) {
  const long n = f.perm.size();
  Eigen::MatrixXd X(n, B.cols());
  Eigen::VectorXd y(n);
  for (long k = 0; k < B.cols(); ++k) {
    for (long i = 0; i < n; ++i) y(f.perm(i)) = B(i, k);
    ldlt_substitute<1>(static_cast<int>(n), f.lcol.data(), f.lrow.data(), f.lval.data(), f.dinv.data(), y.data());
    for (long i = 0; i < n; ++i) X(i, k) = y(f.perm(i));
  }
  return X;
}

}  // namespace deform
