#pragma once
// The skeletal pipeline (thesis chapter 2): the shared precompute (inputs, harmonic influence fields,
// cached), then the job's method from the registry (skeletal_methods.hpp) runs its own stages and
// solves each frame after forward kinematics; each frame is written as a mesh.
#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// Run the stages of a skeletal job up to `last` (precompute, the method's anchors), using the cache.
/// @return  the precompute's figures and, for Stage::kSolve, the frame solve
/// @throws JobError / InputError for bad inputs, RuntimeFailure for a failed factorization
PreparedJob prepare_skeletal(const Job& job, StageCache& cache, Stage last);

}  // namespace deform
