#pragma once
// The skeletal precompute stage's result: inputs, Laplacian, influence fields, root pins.
#include <Eigen/SparseCore>
#include <vector>

#include "pipeline/skeletal_inputs.hpp"
#include "pipeline/stage_cache.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {

struct SkeletalPrecompute {
  SkeletalInputs in;
  Eigen::SparseMatrix<double> L;       ///< #V by #V cotangent Laplacian
  Eigen::MatrixXd W;                   ///< #V by #B harmonic fields (eq. 2.1), from the cache if present
  SparseWeights face_weights;          ///< truncated face fields h_k (section 2.5)
  SparseWeights vertex_weights;        ///< untruncated vertex fields (lbs, dqs baselines only)
  std::vector<int> bones_without_handle;
  int root = 0;                        ///< root bone the pins follow
  std::vector<int> pins;               ///< the root bone's handle vertices
  double fields_ms = 0;
};

/// Load the inputs and compute (or fetch from the cache) the influence fields.
SkeletalPrecompute skeletal_precompute(const Job& job, StageCache& cache);

}  // namespace deform
