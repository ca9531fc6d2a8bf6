#include "skinning/dirichlet_reduction.hpp"

#include <string>

#include "core/error.hpp"

namespace deform {

DirichletSplit dirichlet_split(int n, const std::vector<int>& fixed) {
  DirichletSplit s;
  s.free_index.assign(n, 0);
  s.fixed_index.assign(n, -1);
  for (size_t k = 0; k < fixed.size(); ++k) {
    const int v = fixed[k];
    if (v < 0 || v >= n)
      throw InternalError("dirichlet_split",
                          "fixed index " + std::to_string(v) + " is outside 0.." + std::to_string(n - 1));
    s.fixed_index[v] = static_cast<int>(k);
    s.free_index[v] = -1;
  }
  for (int v = 0; v < n; ++v)
    if (s.free_index[v] >= 0) {
      s.free_index[v] = static_cast<int>(s.free.size());
      s.free.push_back(v);
    }
  s.fixed_count = static_cast<int>(fixed.size());
  return s;
}

DirichletBlocks dirichlet_blocks(const Eigen::SparseMatrix<double>& L, const DirichletSplit& split) {
  const int n = static_cast<int>(split.free_index.size());
  if (L.rows() != n || L.cols() != n)
    throw InternalError("dirichlet_blocks", "the matrix is " + std::to_string(L.rows()) + " by " +
                                                std::to_string(L.cols()) + "; the split has " + std::to_string(n) +
                                                " unknowns");
  const std::vector<int>& free_index = split.free_index;
  std::vector<Eigen::Triplet<double>> tff, tfp;
  tff.reserve(L.nonZeros());
  for (int j = 0; j < n; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (free_index[i] < 0) continue;
      if (free_index[j] >= 0)
        tff.emplace_back(free_index[i], free_index[j], it.value());
      else
        tfp.emplace_back(free_index[i], split.fixed_index[j], it.value());
    }
  const int nf = static_cast<int>(split.free.size());
  DirichletBlocks b;
  b.Lff.resize(nf, nf);
  b.Lff.setFromTriplets(tff.begin(), tff.end());
  b.Lfp.resize(nf, split.fixed_count);
  b.Lfp.setFromTriplets(tfp.begin(), tfp.end());
  return b;
}

}  // namespace deform
