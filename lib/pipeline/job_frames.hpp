#pragma once
// The frames of a job and the output files of a frame.
#include <string>
#include <utility>
#include <vector>

#include "job/job.hpp"

namespace deform {

/// The frames a job defines (from its poses or keys), without running any stage.
/// @throws JobError / InputError if the pose source cannot be read
std::vector<int> job_frames(const Job& job);

/// The first and last frame a job defines (its frames are every frame between), without listing
/// them: a ramp of 1e9 frames costs nothing here. @throws JobError / InputError as job_frames
std::pair<int, int> job_frame_span(const Job& job);

/// The output files of one frame (mesh, image), expanded from the job's patterns.
std::vector<std::string> frame_outputs(const Job& job, int frame);

}  // namespace deform
