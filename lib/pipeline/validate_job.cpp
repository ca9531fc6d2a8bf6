#include "pipeline/validate_job.hpp"

#include "pipeline/job_checks.hpp"
#include "pipeline/job_kinds.hpp"
#include "pipeline/run_job.hpp"

namespace deform {

nlohmann::json validate_job(const Job& job) {
  nlohmann::json r;
  nlohmann::json warnings = nlohmann::json::array();
  r["kind"] = job.kind;
  const std::vector<int> frames = resolve_frames(job, RunOptions{});
  // The checks run makes before its first frame, so that exit 0 here means run will not refuse.
  check_job_outputs(job, frames, report_path(job, RunOptions{}, frames));
  r["frames"] = frames.size();
  if (!frames.empty()) r["frame_range"] = {frames.front(), frames.back()};
  r.update(job_kind(job).validate(job, warnings));
  r["warnings"] = warnings;
  return r;
}

}  // namespace deform
