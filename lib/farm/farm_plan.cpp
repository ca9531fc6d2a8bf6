#include "farm/farm_plan.hpp"

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "core/frame_spec.hpp"
#include "pipeline/job_kinds.hpp"
#include "pipeline/run_job.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

std::string padded_range(int lo, int hi) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%04d", lo, hi);
  return buf;
}

// The chunk's report: the job's report path with its `{frames}` token expanded, or, without a token,
// named after the chunk: out/report.json -> out/report.0001-0025.json.
std::string chunk_report(const std::string& report, const std::vector<int>& frames) {
  if (report.empty()) return "";
  RunOptions o;
  o.report = report;
  Job none;
  if (report.find("{frames}") != std::string::npos) return report_path(none, o, frames);
  const fs::path p(report);
  return (p.parent_path() / (p.stem().string() + "." + padded_range(frames.front(), frames.back()) +
                             p.extension().string()))
      .string();
}

// The merge of the chunks' reports into the job's report, after every solve task. With a `{frames}`
// token and one chunk of every frame, the chunk's report is the job's report itself: that chunk
// writes it, and a merge of it onto itself (which `report merge` refuses) is no task.
void add_merge_task(const Job& job, FarmPlan& plan, const std::vector<std::string>& common,
                    const std::vector<std::string>& solve_ids, const std::vector<std::string>& reports) {
  plan.report = fs::absolute(report_path(job, RunOptions{}, plan.frames)).lexically_normal().string();
  if (reports.size() == 1 && reports.front() == plan.report) return;
  FarmTask m{"merge", "merge", solve_ids, common, "", plan.report};
  m.argv.insert(m.argv.end(), {"report", "merge", "-o", plan.report});
  m.argv.insert(m.argv.end(), reports.begin(), reports.end());
  plan.tasks.push_back(std::move(m));
}

// `arg` in bash's $'...' quoting, every control character as an octal escape: a newline or a tab
// inside a plain '...' would break the plan's one line per task and its tab-separated fields.
std::string ansi_c_quote(const std::string& arg) {
  std::string q = "$'";
  for (char c : arg) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\\' || c == '\'') {
      q += '\\';
      q += c;
    } else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\%03o", u);
      q += esc;
    } else {
      q += c;
    }
  }
  return q + "'";
}

bool has_control_character(const std::string& s) {
  for (char c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  return false;
}

}  // namespace

std::string shell_quote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                          std::string::npos)
    return arg;
  if (has_control_character(arg)) return ansi_c_quote(arg);
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

FarmPlan plan_job(const Job& job, const PlanOptions& options) {
  if (options.chunk <= 0) throw Error("--chunk must be a positive number of frames", kExitBadJob);
  FarmPlan plan;
  plan.job = fs::absolute(job.file).lexically_normal().string();
  plan.cache_dir = fs::absolute(options.cache_dir.empty() ? job.cache_dir : options.cache_dir).lexically_normal().string();
  plan.chunk = options.chunk;
  RunOptions run;
  run.frames = options.frames;
  plan.frames = resolve_frames(job, run);
  const std::string report = job.output.report.empty() ? "" : fs::absolute(job.output.report).lexically_normal().string();
  // Every task names the executable, the cache and the threads itself: no environment is shared.
  std::vector<std::string> common{options.executable};
  common.insert(common.end(), {"--cache", plan.cache_dir});
  if (options.threads > 0) common.insert(common.end(), {"--threads", std::to_string(options.threads)});
  auto command = [&](std::initializer_list<std::string> args) {
    std::vector<std::string> argv = common;
    argv.insert(argv.end(), args);
    return argv;
  };
  plan.tasks.push_back({"precompute", "precompute", {}, command({"precompute", plan.job}), "", ""});
  std::string solve_after = "precompute";
  if (job_kind(job).has_anchors_stage(job)) {
    plan.tasks.push_back({"anchors", "anchors", {"precompute"}, command({"anchors", plan.job}), "", ""});
    solve_after = "anchors";
  }
  std::vector<std::string> solve_ids, reports;
  for (size_t i = 0; i < plan.frames.size(); i += static_cast<size_t>(options.chunk)) {
    const std::vector<int> chunk(plan.frames.begin() + static_cast<long>(i),
                                 plan.frames.begin() + static_cast<long>(std::min(plan.frames.size(), i + options.chunk)));
    FarmTask t;
    t.kind = "solve";
    t.id = "solve-" + padded_range(chunk.front(), chunk.back());
    t.depends_on = {solve_after};
    t.frames = format_frame_spec(chunk);
    t.report = chunk_report(report, chunk);
    // --skip-existing: a retried or preempted task resumes where the killed one stopped.
    t.argv = command({"solve", plan.job, "--frames", t.frames, "--skip-existing"});
    if (!job.output.gltf.empty()) t.argv.push_back("--no-gltf");
    if (!t.report.empty()) t.argv.insert(t.argv.end(), {"--report", t.report});
    solve_ids.push_back(t.id);
    if (!t.report.empty()) reports.push_back(t.report);
    plan.tasks.push_back(std::move(t));
  }
  if (!report.empty() && !reports.empty()) add_merge_task(job, plan, common, solve_ids, reports);
  if (!job.output.gltf.empty()) {
    // One .glb of every chunk's frames, after them all: the chunks leave it (--no-gltf).
    FarmTask g{"gltf", "gltf", solve_ids, common, "", ""};
    g.argv.insert(g.argv.end(), {"export", "gltf", plan.job, "-o", fs::absolute(job.output.gltf).lexically_normal().string(),
                                 "--frames", format_frame_spec(plan.frames)});
    plan.tasks.push_back(std::move(g));
  }
  return plan;
}

nlohmann::json plan_to_json(const FarmPlan& plan) {
  nlohmann::json j;
  j["job"] = plan.job;
  j["cache"] = plan.cache_dir;
  j["chunk"] = plan.chunk;
  j["frames"] = plan.frames.size();
  j["frame_spec"] = format_frame_spec(plan.frames);
  if (!plan.report.empty()) j["report"] = plan.report;
  j["tasks"] = nlohmann::json::array();
  for (const FarmTask& t : plan.tasks) {
    nlohmann::json tj;
    tj["id"] = t.id;
    tj["kind"] = t.kind;
    tj["depends_on"] = t.depends_on;
    if (!t.frames.empty()) tj["frames"] = t.frames;
    if (!t.report.empty()) tj["report"] = t.report;
    tj["argv"] = t.argv;
    std::string cmd;
    for (const auto& a : t.argv) cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
    tj["command"] = cmd;
    j["tasks"].push_back(std::move(tj));
  }
  return j;
}

std::string plan_to_text(const FarmPlan& plan) {
  std::string out = "# deform plan: " + std::to_string(plan.tasks.size()) + " tasks, " +
                    std::to_string(plan.frames.size()) + " frames in chunks of " + std::to_string(plan.chunk) +
                    "\n# job: " + shell_quote(plan.job) + "\n# cache: " + shell_quote(plan.cache_dir) +
                    "\n# ID\tDEPENDS\tCOMMAND\n";
  for (const FarmTask& t : plan.tasks) {
    std::string deps;
    for (const auto& d : t.depends_on) deps += (deps.empty() ? "" : ",") + d;
    std::string cmd;
    for (const auto& a : t.argv) cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
    out += t.id + "\t" + (deps.empty() ? "-" : deps) + "\t" + cmd + "\n";
  }
  return out;
}

}  // namespace deform
