// The frames of a job and the output files of a frame (job_frames.hpp).
#include "pipeline/job_frames.hpp"

#include "core/output_pattern.hpp"
#include "pipeline/job_kinds.hpp"

namespace deform {

std::vector<int> job_frames(const Job& job) { return job_kind(job).frames(job); }

std::pair<int, int> job_frame_span(const Job& job) { return job_kind(job).frame_span(job); }

std::vector<std::string> frame_outputs(const Job& job, int frame) {
  std::vector<std::string> out;
  if (!job.output.mesh.empty()) out.push_back(expand_frame_pattern(job.output.mesh, frame));
  if (!job.output.image.empty()) out.push_back(expand_frame_pattern(job.output.image, frame));
  return out;
}

}  // namespace deform
