#include "pipeline/job_checks.hpp"

#include <filesystem>
#include <map>

#include "core/error.hpp"
#include "core/output_pattern.hpp"
#include "pipeline/job_kinds.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

// The path with `.`/`..` and symbolic links of its existing part resolved, so that `out/../rest.obj`
// and a link to the rest mesh are recognised as the rest mesh.
std::string resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  return p.string();
}

}  // namespace

std::vector<std::string> job_input_files(const Job& job) {
  std::vector<std::string> files{job.file};
  for (const std::string& f : job_kind(job).input_files(job)) files.push_back(f);
  return files;
}

void check_job_outputs(const Job& job, const std::vector<int>& frames, const std::string& report) {
  // Two frames writing one file would race on a farm; refuse a pattern without a frame token.
  if (frames.size() > 1) {
    for (const std::string& p : {job.output.mesh, job.output.image})
      if (!p.empty() && !has_frame_token(p))
        throw JobError(job.file, "/output", "pattern '" + p + "' has no frame token (#, @ or %04d) but " +
                                                std::to_string(frames.size()) + " frames are requested");
  }
  std::map<std::string, std::string> inputs;  // resolved path -> as named in the job
  for (const std::string& f : job_input_files(job)) inputs.emplace(resolved(f), f);
  auto refuse_input = [&](const std::string& output, const std::string& field) {
    auto it = inputs.find(resolved(output));
    if (it != inputs.end())
      throw JobError(job.file, field, "the output " + output + " is the input " + it->second +
                                          ": the run would overwrite it");
  };
  if (!report.empty()) refuse_input(report, "/output/report");
  // A pattern without a token names one file; with one, at most every frame once (frames are few).
  for (const auto& [pattern, field] : {std::pair<std::string, const char*>{job.output.mesh, "/output/mesh"},
                                       std::pair<std::string, const char*>{job.output.image, "/output/image"}}) {
    if (pattern.empty()) continue;
    if (!has_frame_token(pattern) || frames.empty()) {
      refuse_input(pattern, field);
      continue;
    }
    for (int f : frames) refuse_input(expand_frame_pattern(pattern, f), field);
  }
}

}  // namespace deform
