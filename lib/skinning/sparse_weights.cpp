#include "skinning/sparse_weights.hpp"

#include <algorithm>
#include <numeric>

#include "core/error.hpp"

namespace deform {

Eigen::MatrixXd SparseWeights::dense(int bones) const {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(rows(), bones);
  for (int r = 0; r < rows(); ++r)
    for (int e = offset[r]; e < offset[r + 1]; ++e) D(r, bone[e]) += weight[e];
  return D;
}

SparseWeights truncate_weights(const Eigen::MatrixXd& W, double cutoff) {
  if (!(cutoff > 0)) throw InputError("", "the weight cut-off must be in (0, 1]; it is " + std::to_string(cutoff));
  const bool truncate = cutoff < 1.0;
  SparseWeights s;
  s.offset.reserve(W.rows() + 1);
  std::vector<int> idx(W.cols());
  for (long r = 0; r < W.rows(); ++r) {
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return W(r, a) > W(r, b); });
    const size_t start = s.bone.size();
    double sum = 0;
    for (int k : idx) {
      const double w = W(r, k);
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

}  // namespace deform
