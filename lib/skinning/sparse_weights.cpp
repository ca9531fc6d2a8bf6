#include "skinning/sparse_weights.hpp"

#include <functional>

#include "core/error.hpp"

namespace deform {

Eigen::MatrixXd SparseWeights::dense(int bones) const {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(rows(), bones);
  for (int r = 0; r < rows(); ++r)
    for (int e = offset[r]; e < offset[r + 1]; ++e) D(r, bone[e]) += weight[e];
  return D;
}

SparseWeights truncate_rows(long rows, int cols, const std::function<void(long, double*)>& fill_row, double cutoff) {
  if (!(cutoff > 0))
    throw InternalError("truncate_rows", "the weight cut-off must be in (0, 1]; it is " + std::to_string(cutoff));
  const bool truncate = cutoff < 1.0;
  SparseWeights s;
  s.offset.reserve(rows + 1);
  std::vector<int> idx(cols);
  std::vector<double> row(cols);
  for (long r = 0; r < rows; ++r) {
    fill_row(r, row.data());
    // Stable insertion sort by decreasing weight (ties keep increasing bone order): the order
    // std::stable_sort gives, without its per-call buffer allocation (a few dozen bones per row;
    // the allocations were most of a warm farm task's setup).
    for (int k = 0; k < cols; ++k) {
      int j = k;
      while (j > 0 && row[k] > row[idx[j - 1]]) {
        idx[j] = idx[j - 1];
        --j;
      }
      idx[j] = k;
    }
    const size_t start = s.bone.size();
    double sum = 0;
    for (int k : idx) {
      const double w = row[k];
      if (w == 0.0) continue;  // an exact zero carries nothing; negatives (rounding) sort last
      if (truncate && (sum >= cutoff || w < 0)) break;
      s.bone.push_back(k);
      s.weight.push_back(w);
      sum += w;
    }
    if (truncate && sum > 0)
      for (size_t e = start; e < s.weight.size(); ++e) s.weight[e] /= sum;
    s.offset.push_back(static_cast<int>(s.bone.size()));
  }
  return s;
}

SparseWeights truncate_weights(const Eigen::MatrixXd& W, double cutoff) {
  return truncate_rows(W.rows(), static_cast<int>(W.cols()),
                       [&](long r, double* row) {
                         for (long k = 0; k < W.cols(); ++k) row[k] = W(r, k);
                       },
                       cutoff);
}

}  // namespace deform
