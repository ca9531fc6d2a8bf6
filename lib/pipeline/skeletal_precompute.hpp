#pragma once
// The skeletal precompute stage: inputs and the rig (Laplacian, harmonic fields from the cache when
// present, truncated face fields, the factored Poisson system).
#include <memory>

#include "pipeline/skeletal_inputs.hpp"
#include "pipeline/stage_cache.hpp"
#include "skinning/skeletal_deformer.hpp"

namespace deform {

struct SkeletalPrecompute {
  SkeletalInputs in;
  std::shared_ptr<const SkeletalDeformer> rig;
  double precompute_ms = 0;
};

/// Load the inputs and build the rig; the harmonic fields (eq. 2.1) come from the stage cache when a
/// run with the same mesh, handles and bone count stored them.
SkeletalPrecompute skeletal_precompute(const Job& job, StageCache& cache);

}  // namespace deform
