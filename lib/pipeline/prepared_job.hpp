#pragma once
// What a job kind's pipeline hands to the frame driver after its precompute (and anchors) stages.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "job/job.hpp"
#include "pipeline/stage_cache.hpp"

namespace deform {

enum class Stage { kPrecompute, kAnchors, kSolve };

struct PreparedJob {
  /// Solve one frame: compute and write its outputs (atomically), return its report entry
  /// (timings and quality figures). Throws Error on a failure of this frame.
  std::function<nlohmann::json(int frame)> solve_frame;
  nlohmann::json summary;  ///< figures of the precompute (counts, timings, conditioning, notes)
};

/// The frames a job defines (from its poses or keys), without running any stage.
/// @throws JobError / InputError if the pose source cannot be read
std::vector<int> job_frames(const Job& job);

/// The first and last frame a job defines (its frames are every frame between), without listing
/// them: a ramp of 1e9 frames costs nothing here. @throws JobError / InputError as job_frames
std::pair<int, int> job_frame_span(const Job& job);

/// The output files of one frame (mesh, image), expanded from the job's patterns.
std::vector<std::string> frame_outputs(const Job& job, int frame);

/// Run the stages of a skeletal / planar job up to `last` (precompute, anchors), using the cache.
PreparedJob prepare_skeletal(const Job& job, StageCache& cache, Stage last);
PreparedJob prepare_planar(const Job& job, StageCache& cache, Stage last);

}  // namespace deform
