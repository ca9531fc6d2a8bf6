#include "pipeline/job_checks.hpp"

#include <filesystem>
#include <map>

#include "core/atomic_file.hpp"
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

namespace {

// The job's inputs, resolved once, and the refusal of one output path: one that exists and is not a
// regular file (a FIFO, a device node, a folder: the atomic rename would replace it), or one that
// resolves to an input (the run would overwrite it).
class OutputCheck {
 public:
  explicit OutputCheck(const Job& job) : job_(job) {
    for (const std::string& f : job_input_files(job)) inputs_.emplace(resolved(f), f);
  }
  /// @param field  the job's JSON path (/output/report), or an option (-o) when `option`
  void check(const std::string& output, const std::string& field, bool option = false) const {
    std::string problem;
    const std::string kind = non_regular_file_kind(output);
    if (!kind.empty()) problem = "exists and is " + kind + ", not a regular file: refusing to replace it";
    auto it = inputs_.find(resolved(output));
    if (problem.empty() && it != inputs_.end())
      problem = "is the input " + it->second + ": the " + (option ? "export" : "run") + " would overwrite it";
    if (problem.empty()) return;
    if (option) throw InputError(field + " " + output, problem + " (job " + job_.file + ")");
    throw JobError(job_.file, field, "the output " + output + " " + problem);
  }

 private:
  const Job& job_;
  std::map<std::string, std::string> inputs_;  // resolved path -> as named in the job
};

}  // namespace

void check_job_outputs(const Job& job, const std::vector<int>& frames, const std::string& report) {
  // Two frames writing one file would race on a farm; refuse a pattern without a frame token.
  if (frames.size() > 1) {
    for (const std::string& p : {job.output.mesh, job.output.image})
      if (!p.empty() && !has_frame_token(p))
        throw JobError(job.file, "/output", "pattern '" + p + "' has no frame token (#, @ or %04d) but " +
                                                std::to_string(frames.size()) + " frames are requested");
  }
  const OutputCheck outputs(job);
  if (!report.empty()) outputs.check(report, "/output/report");
  if (!job.output.gltf.empty()) outputs.check(job.output.gltf, "/output/gltf");
  // A pattern without a token names one file; with one, at most every frame once (frames are few).
  for (const auto& [pattern, field] : {std::pair<std::string, const char*>{job.output.mesh, "/output/mesh"},
                                       std::pair<std::string, const char*>{job.output.image, "/output/image"}}) {
    if (pattern.empty()) continue;
    if (!has_frame_token(pattern) || frames.empty()) {
      outputs.check(pattern, field);
      continue;
    }
    for (int f : frames) outputs.check(expand_frame_pattern(pattern, f), field);
  }
}

void check_export_output(const Job& job, const std::string& path, const std::string& option) {
  OutputCheck(job).check(path, option, true);
}

void check_export_folder(const Job& job, const std::string& path, const std::string& option) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec))
    throw InputError(option + " " + path, "exists and is not a folder: the pictures go into a folder (job " + job.file + ")");
  for (const std::string& f : job_input_files(job))
    if (std::filesystem::weakly_canonical(f, ec) == std::filesystem::weakly_canonical(path, ec))
      throw InputError(option + " " + path, "is the input " + f + " (job " + job.file + ")");
}

}  // namespace deform
