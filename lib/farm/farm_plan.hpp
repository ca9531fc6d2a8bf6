#pragma once
// `deform plan`: a job as the task list of a farm scheduler (docs/FARM.md): a precompute task, an
// anchors task where the method has one, one solve task per chunk of frames, and a report merge
// (none when the one chunk's report is the job's report itself: `report.{frames}.json`, one chunk).
// The stage cache is the only state the tasks share; every solve task is safe to kill and retry
// (`--skip-existing`) and writes its own report.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "job/job.hpp"

namespace deform {

struct PlanOptions {
  int chunk = 25;          ///< frames per solve task (> 0)
  std::string frames;      ///< frame spec overriding the job's; empty = the job's frames
  std::string cache_dir;   ///< cache folder the tasks share; empty = the job's
  std::string executable;  ///< the deform the tasks run (absolute path)
  int threads = 0;         ///< --threads for every task; 0 = not given (all cores)
};

struct FarmTask {
  std::string id;                       ///< precompute | anchors | solve-FIRST-LAST | merge | gltf
  std::string kind;                     ///< precompute | anchors | solve | merge | gltf
  std::vector<std::string> depends_on;  ///< ids of tasks that must succeed first
  std::vector<std::string> argv;        ///< the exact command line
  std::string frames;                   ///< solve: its frame spec
  std::string report;                   ///< solve: its own report; merge: the merged report
};

struct FarmPlan {
  std::string job, cache_dir, report;
  int chunk = 0;
  std::vector<int> frames;
  std::vector<FarmTask> tasks;
};

/// Build the plan of `job`. @throws Error (exit 2) for a bad chunk size or frames the job does not define
FarmPlan plan_job(const Job& job, const PlanOptions& options);

/// The plan as JSON: {job, cache, chunk, frames, report, tasks: [{id, kind, depends_on, argv, command, ...}]}.
nlohmann::json plan_to_json(const FarmPlan& plan);

/// The plan as text for shell scripts: `#` comment lines (`# job: PATH`, `# cache: DIR`, each path
/// shell-quoted), then one line per task `ID<TAB>DEPENDS<TAB>COMMAND` (DEPENDS comma-separated ids
/// or `-`; COMMAND shell-quoted). No path breaks a line or a field: see shell_quote.
std::string plan_to_text(const FarmPlan& plan);

/// `arg` quoted for a POSIX shell: unchanged if it needs no quotes, else in '...'; an argument with a
/// control character (a newline, a tab) in bash's $'...' with octal escapes (\012, \011), so that
/// the quoted form is one line without tabs (bash, ksh, zsh, busybox sh and POSIX.1-2024 sh read it).
std::string shell_quote(const std::string& arg);

}  // namespace deform
