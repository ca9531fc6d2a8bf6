#pragma once
// The Dirichlet reduction of a Laplacian: with the values x_p of the fixed unknowns given, the free
// rows of L x = b become L_ff x_f = b_f - L_fp x_p. One split serves every constrained solve of
// this module: the influence fields (eq. 2.1, handles fixed), the Poisson stitcher (eq. 2.3, pins
// fixed), the anchors' dual-graph system (eq. 2.5, anchors fixed) and the conditioning estimate
// (libigl has one min_quad_with_fixed for the same job).
#include <Eigen/SparseCore>
#include <vector>

namespace deform {

/// Which of n unknowns are free and which fixed, with each one's index in its own block.
struct DirichletSplit {
  std::vector<int> free_index;   ///< n: index among the free unknowns, -1 for a fixed one
  std::vector<int> fixed_index;  ///< n: position in `fixed` (the last one if repeated), -1 for a free one
  std::vector<int> free;         ///< #free: the free unknowns in increasing order (free_index's inverse)
  int fixed_count = 0;           ///< #fixed = fixed.size(): the columns of L_fp
};

/// Number the free unknowns in increasing order and the fixed ones in the order given.
///
/// @param n      unknowns (the size of L)
/// @param fixed  #fixed indices in [0, n), in the order of the columns of L_fp; a repeated index
///               keeps the column of its last occurrence, the earlier ones stay empty
/// @return       the index maps
/// @throws InternalError if an index is outside [0, n) (callers check what users give)
DirichletSplit dirichlet_split(int n, const std::vector<int>& fixed);

/// The blocks of L seen from the free rows.
struct DirichletBlocks {
  Eigen::SparseMatrix<double> Lff;  ///< #free by #free: L restricted to the free unknowns
  Eigen::SparseMatrix<double> Lfp;  ///< #free by #fixed: the coupling to the fixed ones
};

/// L_ff and L_fp of `split` (compressed, entries sorted, explicit zeros of L kept), built in one
/// pass over L's columns.
///
/// @param L      n by n sparse matrix (a cotangent or dual-graph Laplacian)
/// @param split  dirichlet_split(n, fixed)
/// @return       the two blocks
/// @throws InternalError if L is not n by n
DirichletBlocks dirichlet_blocks(const Eigen::SparseMatrix<double>& L, const DirichletSplit& split);

}  // namespace deform
