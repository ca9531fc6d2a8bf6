#pragma once
// The frame driver: resolves frames, runs the stages, writes every frame's outputs and the report.
#include <string>
#include <vector>

#include "core/error.hpp"
#include "job/job.hpp"
#include "pipeline/prepared_job.hpp"

namespace deform {

struct RunOptions {
  std::string frames;          ///< frame spec overriding the job's; empty = the job's frames
  std::string cache_dir;       ///< overrides the job's cache folder; empty = the job's
  bool skip_existing = false;  ///< skip frames whose outputs all exist (resume a killed task)
  bool dry_run = false;        ///< print frames and output paths, compute nothing
  Stage last_stage = Stage::kSolve;
};

struct RunSummary {
  int frames_total = 0, frames_written = 0, frames_skipped = 0, frames_failed = 0;
  double seconds = 0;
  std::vector<std::string> output_dirs;
  std::vector<std::string> failures;  ///< "frame N: message"
  int first_failure_code = kExitFailure;  ///< exit code of the first failed frame's error
  CacheStats cache;
  /// kExitOk; kExitFramesFailed if some frames failed; if every frame failed, the first failure's
  /// own code (2 for bad input such as frames beyond the poses, 1 for a failure while solving)
  int exit_code() const;
};

/// Run a job (or its first stages). Frames that fail are counted and reported; the others written.
/// @throws Error for failures before the first frame (bad input, precompute failure)
RunSummary run_job(const Job& job, const RunOptions& options);

/// The frames a run would solve: the options' spec if given, else the job's, else all frames.
std::vector<int> resolve_frames(const Job& job, const RunOptions& options);

}  // namespace deform
