#pragma once
// The evaluation loop shared by the Cauchy-type coordinates (Cauchy-Green here, generalized Cauchy
// in lib/conformal): an m by s matrix filled one row per point, in parallel over fixed groups of
// rows, so a row's bytes depend on its point alone.
#include <Eigen/Core>
#include <algorithm>
#include <complex>
#include <vector>

#include "core/parallel.hpp"

namespace deform {

/// Fill an m by s complex matrix row by row. Rows are computed 64 at a time into a row-major buffer
/// and copied as a block: writing one row of the column-major result touches s far-apart cache lines.
///
/// @param m        rows (points)
/// @param s        columns (coordinate functions)
/// @param scratch  size of the two per-chunk scratch vectors passed to `row` (the cage's vertices)
/// @param grain    the least groups of 64 rows per parallel chunk
/// @param row      (long i, std::vector<std::complex<double>>& B, std::vector<double>& lb,
///                 std::complex<double>* out): writes row i's s values to out
/// @return         m by s
template <class RowFn>
Eigen::MatrixXcd coordinate_rows(long m, long s, long scratch, long grain, const RowFn& row) {
  Eigen::MatrixXcd K(m, s);
  const long group = 64;
  parallel_for((m + group - 1) / group, grain, [&](long b, long e) {
    std::vector<std::complex<double>> B(scratch);
    std::vector<double> lb(scratch);
    Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> buf(group, s);
    for (long g = b; g < e; ++g) {
      const long i0 = g * group, len = std::min(group, m - i0);
      for (long q = 0; q < len; ++q) row(i0 + q, B, lb, buf.row(q).data());
      K.middleRows(i0, len) = buf.topRows(len);
    }
  });
  return K;
}

}  // namespace deform
