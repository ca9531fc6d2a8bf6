#pragma once
// The stage model: a job runs precompute -> anchors -> solve, each stage's result cached by a content
// key (stage_cache.hpp). What a job kind hands to the frame driver after its first stages.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace deform {

/// The stages of a job, in order; a run stops after `last` (`deform precompute|anchors|solve`).
enum class Stage { kPrecompute, kAnchors, kSolve };

struct PreparedJob {
  /// Solve one frame: compute and write its outputs (atomically), return its report entry
  /// (timings and quality figures). Throws Error on a failure of this frame. Empty unless the job
  /// was prepared for Stage::kSolve.
  std::function<nlohmann::json(int frame)> solve_frame;
  nlohmann::json summary;  ///< figures of the precompute (counts, timings, conditioning, notes)
};

/// What `deform export` asks of a job kind: the data named `what` written to `path`.
struct ExportRequest {
  std::string what;       ///< weights | anchors | coords (each kind lists what it has)
  std::string path;       ///< the output file
  int function = 0;       ///< coords: the coordinate function, 0-based
  int resolution = 512;   ///< coords: pixels along the longer side of the cage's bounding box
};

}  // namespace deform
