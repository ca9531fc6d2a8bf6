#include "pipeline/run_job.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <new>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/frame_spec.hpp"
#include "core/guarded_mapping.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "core/parallel.hpp"
#include "core/version.hpp"
#include "stage_cache/frame_manifest.hpp"
#include "pipeline/gltf_output.hpp"
#include "pipeline/job_checks.hpp"
#include "pipeline/job_frames.hpp"
#include "pipeline/job_kinds.hpp"

namespace fs = std::filesystem;

namespace deform {

int RunSummary::exit_code() const {
  if (frames_failed == 0) return kExitOk;
  return frames_failed == frames_total - frames_skipped ? first_failure_code : kExitFramesFailed;
}

std::vector<int> resolve_frames(const Job& job, const RunOptions& options) {
  const std::string& spec = !options.frames.empty() ? options.frames : job.frames;
  if (spec.empty()) return job_frames(job);
  // Checked on the spec's ranges before expanding it: `1-10000000` on a 394-pose job is refused at
  // once instead of failing ten million frames one by one.
  const auto [lo, hi] = job_frame_span(job);
  check_frames_defined(spec, lo, hi, !options.frames.empty() ? "--frames" : job.file + ": /frames");
  return parse_frame_spec(spec);
}

std::string report_path(const Job& job, const RunOptions& options, const std::vector<int>& frames) {
  std::string path = options.report.empty() ? job.output.report : options.report;
  const std::string token = "{frames}";
  const size_t at = path.find(token);
  if (at == std::string::npos) return path;
  int lo = 0, hi = 0;
  if (!frames.empty()) {
    lo = *std::min_element(frames.begin(), frames.end());
    hi = *std::max_element(frames.begin(), frames.end());
  }
  char range[64];
  std::snprintf(range, sizeof range, "%04d-%04d", lo, hi);
  return path.replace(at, token.size(), range);
}

std::vector<FrameOutcome> solve_frames(const std::vector<int>& frames, const std::function<nlohmann::json(int)>& solve,
                                       const std::function<void()>& on_done) {
  std::vector<FrameOutcome> outcomes(frames.size());
  std::mutex done_mutex;
  // Frames are independent: several run at once (each frame's own parallel loops then run serially),
  // and every frame's outputs depend on nothing but the frame, so files are identical for any thread
  // count. A frame that throws anything at all is a failed frame; the others go on.
  parallel_tasks(static_cast<long>(frames.size()), [&](long i) {
    FrameOutcome& o = outcomes[static_cast<size_t>(i)];
    const int f = frames[static_cast<size_t>(i)];
    try {
      o.report = solve(f);
    } catch (const Error& e) {
      o.error = e.what();
      o.code = e.exit_code();
    } catch (const std::bad_alloc&) {
      o.error = "out of memory";
      o.code = kExitFailure;
    } catch (const std::exception& e) {
      o.error = std::string("internal error: ") + e.what();
      o.code = kExitFailure;
    } catch (...) {
      o.error = "internal error: unknown exception";
      o.code = kExitFailure;
    }
    if (!o.error.empty()) log_warning("frame " + std::to_string(f) + " failed: " + o.error);
    std::lock_guard<std::mutex> lock(done_mutex);
    if (on_done) on_done();
  });
  return outcomes;
}

namespace {

/// --dry-run: the kind's checks of the inputs (validate's, warnings printed), so that a dry run
/// refuses what the run would refuse before its first frame, with the same error and exit code; then
/// the frames and their outputs. Writes nothing.
void dry_run(const Job& job, const std::vector<int>& frames, const std::string& report_file,
             const std::string& cache_dir) {
  nlohmann::json warnings = nlohmann::json::array();
  job_kind(job).validate(job, warnings);
  for (const auto& w : warnings) log_warning(w.get<std::string>());
  for (int f : frames) {
    std::printf("frame %d:", f);
    for (const auto& o : frame_outputs(job, f)) std::printf(" %s", o.c_str());
    std::printf("\n");
  }
  if (!job.output.gltf.empty()) std::printf("gltf: %s\n", job.output.gltf.c_str());
  if (!report_file.empty()) std::printf("report: %s\n", report_file.c_str());
  std::printf("cache: %s\n", cache_dir.c_str());
}

/// Temporaries of killed runs (their PID dead, their lock free) swept from the folders this run
/// writes: outputs, report, cache. @return how many were removed
int sweep_run_folders(const std::vector<std::string>& output_dirs, const std::string& report_file,
                      const std::string& cache_dir) {
  std::set<std::string> sweep(output_dirs.begin(), output_dirs.end());
  if (!report_file.empty()) sweep.insert(fs::path(report_file).parent_path().string());
  if (!cache_dir.empty()) {
    sweep.insert(cache_dir);
    sweep.insert((fs::path(cache_dir) / "frames").string());
  }
  int swept = 0;
  for (const auto& d : sweep) swept += sweep_stale_temporaries(d);
  if (swept > 0) log_info("removed " + std::to_string(swept) + " temporary file(s) left by killed runs");
  return swept;
}

/// The report of a run: the precompute summary, then every frame's entry (skipped frames too: a
/// retried chunk whose frames were all written before it was killed still reports every frame it
/// covers, which `deform report merge` counts), in frame order. Timings differ between runs; they
/// stay in the report (not in the frame outputs, which are byte-identical across runs and threads).
void write_run_report(const Job& job, const std::string& file, const nlohmann::json& precompute,
                      nlohmann::json frames_json, const std::vector<int>& skipped) {
  nlohmann::json report;
  report["tool"] = std::string("deform ") + version();
  report["job"] = job.file;
  report["kind"] = job.kind;
  if (!precompute.is_null()) report["precompute"] = precompute;
  for (int f : skipped) frames_json.push_back({{"frame", f}, {"skipped", true}});
  std::stable_sort(frames_json.begin(), frames_json.end(),
                   [](const nlohmann::json& a, const nlohmann::json& b) { return a["frame"].get<int>() < b["frame"].get<int>(); });
  report["frames"] = std::move(frames_json);
  write_text_atomic(file, report.dump(2) + "\n");
}

/// The frames' outcomes counted into `summary`, as the report's frame entries.
nlohmann::json collect_outcomes(const std::vector<int>& todo, std::vector<FrameOutcome>& outcomes, RunSummary& summary) {
  nlohmann::json frames_json = nlohmann::json::array();
  for (size_t i = 0; i < outcomes.size(); ++i) {
    FrameOutcome& o = outcomes[i];
    if (o.error.empty()) {
      ++summary.frames_written;
      o.report["frame"] = todo[i];
      frames_json.push_back(std::move(o.report));
    } else {
      if (summary.frames_failed++ == 0) summary.first_failure_code = o.code;
      summary.failures.push_back("frame " + std::to_string(todo[i]) + ": " + o.error);
      frames_json.push_back({{"frame", todo[i]}, {"error", o.error}});
    }
  }
  return frames_json;
}

/// output.gltf after the frames: every frame of the run that did not fail (skipped ones read back
/// from their meshes). @return the report's figures of it
nlohmann::json write_run_gltf(const Job& job, const std::vector<int>& frames, const std::vector<FrameOutcome>& outcomes,
                              const std::vector<int>& todo, FrameMeshes& meshes) {
  std::set<int> failed;
  for (size_t i = 0; i < outcomes.size(); ++i)
    if (!outcomes[i].error.empty()) failed.insert(todo[i]);
  std::vector<int> kept;
  for (int f : frames)
    if (!failed.count(f)) kept.push_back(f);
  std::sort(kept.begin(), kept.end());
  if (kept.empty()) return nullptr;
  if (!failed.empty())
    log_warning(job.file + ": " + job.output.gltf + " holds " + std::to_string(kept.size()) + " frames, without the " +
                std::to_string(failed.size()) + " that failed");
  const auto t0 = std::chrono::steady_clock::now();
  write_job_gltf(job, kept, &meshes, job.output.gltf);
  return {{"file", job.output.gltf}, {"frames", kept.size()},
          {"write_ms", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}};
}

}  // namespace

RunSummary run_job(const Job& job, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool solve = options.last_stage == Stage::kSolve;
  RunSummary summary;
  const std::vector<int> frames = solve ? resolve_frames(job, options) : std::vector<int>{};
  summary.frames_total = static_cast<int>(frames.size());
  const std::string report_file = solve ? report_path(job, options, frames) : "";
  check_job_outputs(job, frames, report_file);
  std::set<std::string> dirs;
  for (int f : frames)
    for (const auto& o : frame_outputs(job, f)) dirs.insert(fs::path(o).parent_path().string());
  summary.output_dirs.assign(dirs.begin(), dirs.end());
  const std::string cache_dir = options.cache_dir.empty() ? job.cache_dir : options.cache_dir;
  if (options.dry_run) {
    dry_run(job, frames, report_file, cache_dir);
    return summary;
  }
  summary.temporaries_swept = sweep_run_folders(summary.output_dirs, report_file, cache_dir);
  // Frames to solve (after --skip-existing), decided before precompute so a finished chunk costs
  // nothing. A frame is done only if every output is complete (frame_manifest.hpp).
  std::vector<int> todo, skipped;
  for (int f : frames) {
    bool done = options.skip_existing;
    for (const auto& o : frame_outputs(job, f)) done = done && frame_output_complete(cache_dir, o);
    (done ? skipped : todo).push_back(f);
  }
  summary.frames_skipped = static_cast<int>(skipped.size());
  const auto finish = [&](const nlohmann::json& precompute, nlohmann::json frames_json) {
    // A cache file truncated under the run: exit 1 naming it, whatever the frames did
    // (core/guarded_mapping.hpp; the frames written after it failed already).
    check_guarded_mappings();
    if (solve && !report_file.empty()) {
      write_run_report(job, report_file, precompute, std::move(frames_json), skipped);
      summary.report = report_file;
    }
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return summary;
  };
  if (solve && todo.empty()) {
    // Every frame written before (a resumed run): the .glb may still be missing.
    if (!job.output.gltf.empty() && !frames.empty() && !options.no_gltf) {
      std::vector<int> sorted(frames);
      std::sort(sorted.begin(), sorted.end());
      write_job_gltf(job, sorted, nullptr, job.output.gltf);
    }
    return finish(nullptr, nlohmann::json::array());
  }
  StageCache cache(cache_dir);
  PreparedJob prepared = job_kind(job).prepare(job, cache, options.last_stage);
  Progress progress(static_cast<long>(todo.size()));
  std::vector<FrameOutcome> outcomes;
  if (solve) {
    outcomes = solve_frames(
        todo,
        [&](int f) {
          nlohmann::json r = prepared.solve_frame(f);
          for (const auto& o : frame_outputs(job, f)) record_frame_output(cache_dir, o);
          return r;
        },
        [&] { progress.advance(); });
  }
  nlohmann::json frames_json = collect_outcomes(todo, outcomes, summary);
  summary.cache = cache.stats();
  if (solve && prepared.meshes && !options.no_gltf) prepared.summary["gltf"] = write_run_gltf(job, frames, outcomes, todo, *prepared.meshes);
  return finish(prepared.summary, std::move(frames_json));
}

}  // namespace deform
