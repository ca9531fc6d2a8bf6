#pragma once
// Per-element weight lists (face fields h_k, vertex weights w_k, later anchor bases u_i), stored
// compressed by row: most faces feel one to three bones (thesis section 2.5).
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace deform {

/// Compressed rows of (bone, weight) pairs, each row sorted by DECREASING weight, so entry 0 of a
/// row is its dominant bone (the R_1 of section 2.3.2). Ties keep increasing bone order.
struct SparseWeights {
  std::vector<int> offset{0};  ///< #rows+1 start of each row in `bone` / `weight`
  std::vector<int> bone;       ///< bone index per entry
  std::vector<double> weight;  ///< weight per entry
  int rows() const { return static_cast<int>(offset.size()) - 1; }
  int count(int row) const { return offset[row + 1] - offset[row]; }
  /// Dense #rows by `bones` copy (for tests and export).
  Eigen::MatrixXd dense(int bones) const;
};

/// Per-row truncation of section 2.5: sort a row's weights in decreasing order, keep the largest
/// until their sum reaches `cutoff`, rescale the kept ones to sum to 1. A face at 0.97/0.03 with
/// cutoff 0.95 becomes 1/0. A cutoff >= 1 disables truncation: every nonzero weight is kept
/// unchanged (no rescaling), so rounding in the sum can never drop a weight.
///
/// @param W       #rows by #B dense weights (rows summing to 1 where a handle reaches)
/// @param cutoff  in (0, 1]; values above 1 act as 1
/// @return        the truncated rows
/// @throws InternalError if cutoff is not positive (the job parser refuses such a cut-off)
SparseWeights truncate_weights(const Eigen::MatrixXd& W, double cutoff);

/// The same truncation of rows produced on the fly, so no dense #rows by #B matrix is built (its
/// fresh pages cost more than the work on this kind of machine).
///
/// @param rows      number of rows
/// @param cols      #B weights per row
/// @param fill_row  fill_row(r, out) writes row r's #B weights to out[0 .. cols)
/// @param cutoff    as in truncate_weights
/// @return          identical to truncate_weights of the dense matrix of those rows
/// @throws InternalError as truncate_weights
SparseWeights truncate_rows(long rows, int cols, const std::function<void(long, double*)>& fill_row, double cutoff);

}  // namespace deform
