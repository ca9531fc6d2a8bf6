#pragma once
// The Poisson rig of a skeletal job (thesis 2.3.2) with its factor from the stage cache: a warm farm
// task restores the reduced Laplacian and its LDLT factor (kSkeletalPoissonStage) instead of
// assembling the cotangent Laplacian and factoring it on every task.
#include <memory>

#include "skeletal_job/skeletal_precompute.hpp"
#include "stage_cache/stage_cache.hpp"
#include "skinning/skeletal_deformer.hpp"

namespace deform {

/// The rig of `pre` (fields, cut-off, pin mode, root bone) with its Poisson factor loaded from
/// `cache` when a run with the same rest mesh, pins and pin mode stored it, else factored and stored.
/// A loaded entry that does not fit (shapes, indices, finiteness; PoissonStitcher checks) is
/// reported and recomputed.
///
/// @param pre    the shared skeletal precompute (inputs, fields W, options, validated root bone)
/// @param cache  stage cache (an empty folder disables it: the factor is computed)
/// @return       the rig, ready to pose
/// @throws InputError / RuntimeFailure as SkeletalDeformer
std::shared_ptr<const SkeletalDeformer> skeletal_poisson_rig(const SkeletalPrecompute& pre, StageCache& cache);

}  // namespace deform
