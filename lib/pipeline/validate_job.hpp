#pragma once
// `deform validate`: everything a run would check before its first frame, without writing outputs.
#include <nlohmann/json.hpp>

#include "job/job.hpp"

namespace deform {

/// Load the job's inputs and check them. Returns figures (counts, frames, conditioning) and
/// "warnings" (a list of strings). @throws JobError / InputError on the first hard error
nlohmann::json validate_job(const Job& job);

}  // namespace deform
