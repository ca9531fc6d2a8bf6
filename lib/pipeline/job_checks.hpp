#pragma once
// The checks `run` makes before its first frame, shared with `validate` so that `validate` exit 0
// means `run` will not refuse the job (issue 10's adversarial pass).
#include <string>
#include <vector>

#include "job/job.hpp"

namespace deform {

/// Refuse outputs that would go wrong on a farm: several frames into a pattern without a frame token
/// (they would overwrite one file), and an output (any frame's mesh or image, or the report) that
/// resolves to one of the job's inputs (the job file, rest mesh, skeleton, handles, poses, image,
/// cage, mesh), which the run would overwrite.
///
/// @param job     a parsed job
/// @param frames  the frames the run solves
/// @param report  the report path the run writes (after any override); empty = none
/// @throws JobError (exit 2) naming /output
void check_job_outputs(const Job& job, const std::vector<int>& frames, const std::string& report);

/// Every input file a job reads (absolute paths as in the job), including the job file itself.
std::vector<std::string> job_input_files(const Job& job);

}  // namespace deform
