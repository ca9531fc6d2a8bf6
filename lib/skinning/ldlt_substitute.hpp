#pragma once
// The solve with a factor P A P^T = L D L^T held as plain arrays (unit lower L by columns, 1/D):
// one sweep shared by the Poisson stitcher's per-frame solve (3 coordinates at once, on the hot
// path) and the influence fields' solve (one handle at a time). Header-only so that the column
// count is a compile-time constant the loops unroll over.

namespace deform {

/// Y <- L^-T D^-1 L^-1 Y, for C right-hand sides interleaved by row (Y[C * i + c] is row i of
/// column c), already permuted by P. The operation order per column is the same for every C.
///
/// @param n     rows of L
/// @param lcol  n+1 column starts of the strictly lower part of L
/// @param lrow  row of each entry (greater than its column)
/// @param lval  value of each entry
/// @param dinv  n reciprocals of D
/// @param Y     n * C values, overwritten
template <int C>
inline void ldlt_substitute(int n, const int* lcol, const int* lrow, const double* lval, const double* dinv,
                            double* Y) {
  for (int j = 0; j < n; ++j) {  // L z = y
    double a[C];
    for (int c = 0; c < C; ++c) a[c] = Y[C * j + c];
    for (int p = lcol[j]; p < lcol[j + 1]; ++p) {
      double* r = Y + C * lrow[p];
      const double l = lval[p];
      for (int c = 0; c < C; ++c) r[c] -= l * a[c];
    }
  }
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < C; ++c) Y[C * j + c] *= dinv[j];
  for (int j = n - 1; j >= 0; --j) {  // L^T x = D^-1 z
    double a[C];
    for (int c = 0; c < C; ++c) a[c] = Y[C * j + c];
    for (int p = lcol[j]; p < lcol[j + 1]; ++p) {
      const double* r = Y + C * lrow[p];
      const double l = lval[p];
      for (int c = 0; c < C; ++c) a[c] -= l * r[c];
    }
    for (int c = 0; c < C; ++c) Y[C * j + c] = a[c];
  }
}

}  // namespace deform
