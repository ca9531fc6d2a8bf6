#pragma once
// The frame driver: resolves frames, runs the stages, writes every frame's outputs and the report.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

struct RunOptions {
  std::string frames;          ///< frame spec overriding the job's; empty = the job's frames
  std::string cache_dir;       ///< overrides the job's cache folder; empty = the job's
  std::string report;          ///< overrides the job's report path; empty = the job's
  bool skip_existing = false;  ///< skip frames whose outputs are complete (resume a killed task)
  bool dry_run = false;        ///< check the job as validate does, print frames and output paths, write nothing
  /// Leave output.gltf unwritten: a farm chunk, whose plan assembles the .glb after every chunk
  /// (`export gltf`), so that chunks never race on one file.
  bool no_gltf = false;
  Stage last_stage = Stage::kSolve;
};

struct RunSummary {
  int frames_total = 0, frames_written = 0, frames_skipped = 0, frames_failed = 0;
  double seconds = 0;
  std::vector<std::string> output_dirs;
  std::vector<std::string> failures;  ///< "frame N: message"
  int first_failure_code = kExitFailure;  ///< exit code of the first failed frame's error
  int temporaries_swept = 0;          ///< stale `.NAME.tmp-PID-N` files of killed runs removed
  std::string report;                 ///< the report written (pattern expanded); empty = none
  CacheStats cache;
  /// kExitOk; kExitFramesFailed if some frames failed; if every frame failed, the first failure's
  /// own code (2 for bad input such as frames beyond the poses, 1 for a failure while solving)
  int exit_code() const;
};

/// Run a job (or its first stages). Frames that fail are counted and reported; the others written.
/// @throws Error for failures before the first frame (bad input, precompute failure, frames the job
///         does not define, an output that is an input)
RunSummary run_job(const Job& job, const RunOptions& options);

/// The frames a run would solve: the options' spec if given, else the job's, else all frames.
/// @throws Error (exit 2) if a spec names frames the job does not define (naming them)
std::vector<int> resolve_frames(const Job& job, const RunOptions& options);

/// The report path of a run of `frames`: the options' or the job's, its `{frames}` token replaced by
/// the first and last frame (`FIRST-LAST`, 4-digit padded: report.0001-0025.json), so that farm
/// chunks write one report each. Empty if the run writes no report.
std::string report_path(const Job& job, const RunOptions& options, const std::vector<int>& frames);

/// One frame's result: its report entry, or the error that failed it.
struct FrameOutcome {
  nlohmann::json report;
  std::string error;     ///< empty if the frame succeeded
  int code = kExitOk;    ///< exit code of the error (kExitFailure for anything not deform's own)
};

/// Solve `frames` with `solve` (several at once), catching anything a frame throws (deform's errors,
/// std::bad_alloc, library exceptions, non-standard throws) as a failure of that frame alone.
///
/// @param frames     frame numbers, #N
/// @param solve      solves one frame, returns its report entry
/// @param on_done    called after each frame (from the coordinating thread), e.g. progress
/// @return           #N outcomes in the order of `frames`
std::vector<FrameOutcome> solve_frames(const std::vector<int>& frames, const std::function<nlohmann::json(int)>& solve,
                                       const std::function<void()>& on_done = nullptr);

}  // namespace deform
