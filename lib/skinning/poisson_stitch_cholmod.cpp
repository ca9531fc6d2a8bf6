#include "skinning/poisson_stitch_cholmod.hpp"

#include <cholmod.h>
#include <dlfcn.h>

#include <string>

#include "core/error.hpp"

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

[[noreturn]] void fail(const std::string& what, const cholmod_common& c) {
  std::string why = c.status == CHOLMOD_OUT_OF_MEMORY ? "out of memory"
                    : c.status == CHOLMOD_NOT_POSDEF   ? "the matrix is not positive definite"
                                                       : "CHOLMOD status " + std::to_string(c.status);
  throw RuntimeFailure("Poisson stitching: the constrained Laplacian could not be factored (CHOLMOD " + what + ": " +
                       why + ")");
}

}  // namespace

LdltArrays cholmod_ldlt(const Eigen::SparseMatrix<double>& A_in) {
  pin_blas_to_one_thread();
  Eigen::SparseMatrix<double> A = A_in;
  A.makeCompressed();
  const int n = static_cast<int>(A.rows());
  CholmodSession s;
  // A view of Eigen's compressed columns (no copy); stype -1: CHOLMOD reads the lower triangle.
  cholmod_sparse a{};
  a.nrow = a.ncol = static_cast<size_t>(n);
  a.nzmax = static_cast<size_t>(A.nonZeros());
  a.p = A.outerIndexPtr();
  a.i = A.innerIndexPtr();
  a.x = A.valuePtr();
  a.stype = -1;
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  cholmod_factor* L = cholmod_analyze(&a, &s.c);
  if (!L) fail("analysis", s.c);
  const auto release = [&] { cholmod_free_factor(&L, &s.c); };
  if (!cholmod_factorize(&a, L, &s.c) || s.c.status != CHOLMOD_OK || L->minor < L->n) {
    const cholmod_common c = s.c;
    release();
    fail("factorization", c);
  }
  // Supernodal L L^T to a packed, column-ordered simplicial L D L^T: each column's first entry is
  // its diagonal, holding D(j); the rest are unit-lower L's entries below it.
  if (!cholmod_change_factor(CHOLMOD_REAL, /*to_ll=*/0, /*to_super=*/0, /*to_packed=*/1, /*to_monotonic=*/1, L, &s.c) ||
      L->is_super || L->is_ll || L->itype != CHOLMOD_INT) {
    const cholmod_common c = s.c;
    release();
    fail("conversion to L D L^T", c);
  }
  const int* Lp = static_cast<const int*>(L->p);
  const int* Li = static_cast<const int*>(L->i);
  const double* Lx = static_cast<const double*>(L->x);
  const int* Perm = static_cast<const int*>(L->Perm);
  LdltArrays f;
  f.lcol.resize(n + 1);
  f.lcol(0) = 0;
  f.dinv.resize(n);
  long nnz = 0;
  for (int j = 0; j < n; ++j)
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) nnz += Li[p] != j;
  f.lrow.resize(nnz);
  f.lval.resize(nnz);
  long k = 0;
  bool every_diagonal = true;
  for (int j = 0; j < n; ++j) {
    bool diagonal = false;
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) {
      if (Li[p] == j) {
        f.dinv(j) = 1.0 / Lx[p];
        diagonal = true;
      } else {
        f.lrow(k) = Li[p];
        f.lval(k) = Lx[p];
        ++k;
      }
    }
    f.lcol(j + 1) = static_cast<int>(k);
    every_diagonal = every_diagonal && diagonal;
  }
  // CHOLMOD factors A(Perm, Perm): row Perm[k] of A is row k of the permuted system, so the
  // stitcher's perm (row i goes to perm(i)) is Perm's inverse.
  f.perm.resize(n);
  for (int r = 0; r < n; ++r) f.perm(Perm[r]) = r;
  release();
  if (!every_diagonal || !f.dinv.allFinite())
    throw RuntimeFailure("Poisson stitching: CHOLMOD's L D L^T factor lacks a usable diagonal");
  return f;
}

}  // namespace deform
