#include <cstdio>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/job_kinds.hpp"

namespace deform::cli {

int run_command(const std::string& job_file, const RunOptions& options) {
  const Job job = load_job(job_file);
  const RunSummary s = run_job(job, options);
  if (options.dry_run) return kExitOk;
  if (options.last_stage == Stage::kAnchors && !job_kind(job).has_anchors_stage(job))
    log_info("anchors: this job's method has no anchors stage; the precompute it depends on is cached");
  if (options.last_stage != Stage::kSolve) {
    log_info(std::string(options.last_stage == Stage::kPrecompute ? "precompute" : "anchors") +
             " done in " + std::to_string(s.seconds).substr(0, 6) + " s (cache: " +
             (options.cache_dir.empty() ? job.cache_dir : options.cache_dir) + ")");
    return kExitOk;
  }
  std::string where;
  for (const auto& d : s.output_dirs) where += (where.empty() ? "" : ", ") + d;
  char line[512];
  std::snprintf(line, sizeof line, "deform: %d frame%s written, %d skipped, %d failed in %.2f s -> %s",
                s.frames_written, s.frames_written == 1 ? "" : "s", s.frames_skipped, s.frames_failed,
                s.seconds, where.c_str());
  log_info(line);
  // Every frame failed: the run is an error, so it ends on an error line naming the cause (the first
  // failure, which names its input file), printed even with --quiet.
  if (s.frames_failed > 0 && s.exit_code() != kExitFramesFailed && !s.failures.empty())
    std::fprintf(stderr, "deform: every frame failed; %s\n", s.failures.front().c_str());
  return s.exit_code();
}

}  // namespace deform::cli
