#include "pipeline/run_job.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/frame_spec.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "core/parallel.hpp"
#include "core/version.hpp"

namespace fs = std::filesystem;

namespace deform {

int RunSummary::exit_code() const {
  if (frames_failed == 0) return kExitOk;
  return frames_failed == frames_total - frames_skipped ? first_failure_code : kExitFramesFailed;
}

std::vector<int> resolve_frames(const Job& job, const RunOptions& options) {
  if (!options.frames.empty()) return parse_frame_spec(options.frames);
  if (!job.frames.empty()) return parse_frame_spec(job.frames);
  return job_frames(job);
}

std::vector<std::string> frame_outputs(const Job& job, int frame) {
  std::vector<std::string> out;
  if (!job.output.mesh.empty()) out.push_back(expand_frame_pattern(job.output.mesh, frame));
  if (!job.output.image.empty()) out.push_back(expand_frame_pattern(job.output.image, frame));
  return out;
}

RunSummary run_job(const Job& job, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RunSummary summary;
  const std::vector<int> frames = options.last_stage == Stage::kSolve ? resolve_frames(job, options) : std::vector<int>{};
  summary.frames_total = static_cast<int>(frames.size());
  // Two frames writing one file would race on a farm; refuse a pattern without a frame token.
  if (frames.size() > 1) {
    for (const std::string& p : {job.output.mesh, job.output.image})
      if (!p.empty() && !has_frame_token(p))
        throw JobError(job.file, "/output", "pattern '" + p + "' has no frame token (#, @ or %04d) but " +
                                                std::to_string(frames.size()) + " frames are requested");
  }
  std::set<std::string> dirs;
  for (int f : frames)
    for (const auto& o : frame_outputs(job, f)) dirs.insert(fs::path(o).parent_path().string());
  summary.output_dirs.assign(dirs.begin(), dirs.end());

  if (options.dry_run) {
    for (int f : frames) {
      std::printf("frame %d:", f);
      for (const auto& o : frame_outputs(job, f)) std::printf(" %s", o.c_str());
      std::printf("\n");
    }
    if (!job.output.report.empty()) std::printf("report: %s\n", job.output.report.c_str());
    std::printf("cache: %s\n", (options.cache_dir.empty() ? job.cache_dir : options.cache_dir).c_str());
    return summary;
  }

  // Frames to solve (after --skip-existing), decided before precompute so a finished chunk costs nothing.
  std::vector<int> todo;
  for (int f : frames) {
    bool all_exist = options.skip_existing;
    for (const auto& o : frame_outputs(job, f)) all_exist = all_exist && fs::exists(o);
    if (all_exist) ++summary.frames_skipped;
    else todo.push_back(f);
  }
  StageCache cache(options.cache_dir.empty() ? job.cache_dir : options.cache_dir);
  if (options.last_stage == Stage::kSolve && todo.empty()) {
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return summary;
  }
  PreparedJob prepared = job.kind == "skeletal" ? prepare_skeletal(job, cache, options.last_stage)
                                                : prepare_planar(job, cache, options.last_stage);
  nlohmann::json report;
  report["tool"] = std::string("deform ") + version();
  report["job"] = job.file;
  report["kind"] = job.kind;
  report["precompute"] = prepared.summary;
  // Frames are independent: several run at once (each frame's own parallel loops then run serially),
  // and every frame's outputs depend on nothing but the frame, so files are identical for any thread
  // count. Reports are gathered by frame index and written in frame order.
  std::vector<nlohmann::json> frame_reports(todo.size());
  std::vector<std::string> errors(todo.size());
  std::vector<int> error_codes(todo.size(), kExitOk);
  Progress progress(static_cast<long>(todo.size()));
  std::mutex progress_mutex;
  parallel_tasks(static_cast<long>(todo.size()), [&](long i) {
    const int f = todo[static_cast<size_t>(i)];
    try {
      frame_reports[static_cast<size_t>(i)] = prepared.solve_frame(f);
    } catch (const Error& e) {
      errors[static_cast<size_t>(i)] = e.what();
      error_codes[static_cast<size_t>(i)] = e.exit_code();
      log_warning("frame " + std::to_string(f) + " failed: " + e.what());
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.advance();
  });
  nlohmann::json frames_json = nlohmann::json::array();
  for (size_t i = 0; i < todo.size(); ++i) {
    if (errors[i].empty()) {
      ++summary.frames_written;
      frame_reports[i]["frame"] = todo[i];
      frames_json.push_back(std::move(frame_reports[i]));
    } else {
      if (summary.frames_failed++ == 0) summary.first_failure_code = error_codes[i];
      summary.failures.push_back("frame " + std::to_string(todo[i]) + ": " + errors[i]);
      frames_json.push_back({{"frame", todo[i]}, {"error", errors[i]}});
    }
  }
  summary.cache = cache.stats();
  if (!job.output.report.empty() && options.last_stage == Stage::kSolve) {
    report["frames"] = std::move(frames_json);
    // Timings differ between runs; they stay in the report (not in the frame outputs, which are
    // byte-identical across runs and thread counts).
    write_text_atomic(job.output.report, report.dump(2) + "\n");
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace deform
