#pragma once
// The skeletal precompute stage shared by every skeletal method: inputs, the harmonic influence
// fields (eq. 2.1, from the stage cache when present) and the root bone. What a method builds on top
// (Poisson factor, face fields, examples) belongs to the method (skeletal_method.hpp).
#include <memory>

#include "skeletal_job/skeletal_inputs.hpp"
#include "stage_cache/stage_cache.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/skeletal_deformer.hpp"

namespace deform {

struct SkeletalPrecompute {
  SkeletalInputs in;
  /// W: #V by #B vertex fields, bones without handle; shared with the rigs built on it (no copy of W)
  std::shared_ptr<const InfluenceFields> fields;
  SkinningOptions options; ///< cut-off, pin mode, requested root bone
  int root_bone = -1;      ///< the bone the Poisson pins follow (validated)
  std::string source;      ///< name for error messages about the handles
  double precompute_ms = 0;
};

/// Load the inputs and the harmonic fields (eq. 2.1); they come from the stage cache when a run with
/// the same mesh, handles and bone count stored them.
/// @throws JobError / InputError
SkeletalPrecompute skeletal_precompute(const Job& job, StageCache& cache);

}  // namespace deform
