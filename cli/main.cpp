// The `deform` executable: command-line parsing (CLI11) and the one place where errors are caught
// and turned into messages and exit codes (DESIGN.md section 4).
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/parallel.hpp"
#include "core/version.hpp"

using namespace deform;

namespace {

// Output that could not be written (`> /dev/full`, a closed pipe) is a failure, not exit 0.
int with_stdout_checked(int code) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "deform: cannot write to standard output: %s\n", std::strerror(errno));
    return code == kExitOk ? kExitFailure : code;
  }
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  cli::install_stop_signals();
  cli::use_huge_page_heap();
  CLI::App app{"deform: detail-preserving shape deformation (Weber 2010) as a batch pipeline.\n"
               "Exit codes: 0 ok, 1 failure, 2 bad usage or bad job, 3 some frames failed (if all did: their code),\n"
               "128+N stopped by signal N (143 SIGTERM, 130 SIGINT; temporaries removed);\n"
               "diff: 0 pass, 1 warning, 2 failure, 4 unreadable input, 5 bad usage.",
               "deform"};
  app.set_version_flag("--version", std::string("deform ") + version());
  app.require_subcommand(1);
  app.fallthrough();
  int threads = 0;
  bool quiet = false, verbose = false;
  std::string cache_dir;
  app.add_option("--threads", threads, "worker threads (default: all cores); outputs do not depend on it")
      ->check(CLI::Range(0, 1024));
  app.add_flag("-q,--quiet", quiet, "print errors only (no progress)");
  app.add_flag("-v,--verbose", verbose, "print stage details and cache hits");
  app.add_option("--cache", cache_dir, "stage cache folder (default: the job's \"cache\", else out/cache)");
  std::string max_memory;
  app.add_option("--max-memory", max_memory,
                 "memory to plan for, e.g. 4G or 512M (default: half of the machine's or the cgroup's); a planar "
                 "coordinate matrix beyond half of it is evaluated in blocks of points; outputs do not depend on it")
      ->check([](const std::string& s) {
        return parse_memory_size(s) > 0 ? std::string() : "'" + s + "' is no memory size such as 4G, 512M or 2000000000";
      });

  std::string job_file;
  RunOptions run_opts;
  std::vector<CLI::Option*> frames_options;
  auto add_job_command = [&](const char* name, const char* help, Stage stage, bool frames) {
    CLI::App* c = app.add_subcommand(name, help);
    c->add_option("job", job_file, "job file (JSON)")->required();
    if (frames) {
      frames_options.push_back(c->add_option("--frames", run_opts.frames,
                                             "frames to solve: 1-100, 1001-1100x2, 1,3,7-9 (within the job's frames)"));
      c->add_flag("--skip-existing", run_opts.skip_existing,
                  "skip frames whose outputs are complete (resume a killed task; docs/FARM.md)");
      c->add_option("--report", run_opts.report,
                    "report file instead of the job's; {frames} becomes FIRST-LAST (one report per farm chunk)");
      c->add_flag("--dry-run", run_opts.dry_run, "print the resolved frames and output paths, do nothing");
    }
    c->callback([&, stage] { run_opts.last_stage = stage; });
    return c;
  };
  CLI::App* run = add_job_command("run", "run the whole pipeline: precompute, anchors, solve every frame",
                                  Stage::kSolve, true);
  CLI::App* pre = add_job_command("precompute", "stage 1: fields, factorization, coordinates (cached)",
                                  Stage::kPrecompute, false);
  CLI::App* anc = add_job_command("anchors", "stage 2: example encoding and anchor selection (cached)",
                                  Stage::kAnchors, false);
  CLI::App* sol = add_job_command("solve", "stage 3: solve frames, reusing cached stages", Stage::kSolve, true);

  CLI::App* val = app.add_subcommand("validate", "check a job and its inputs without running it");
  val->add_option("job", job_file, "job file (JSON)")->required();

  std::string diff_a, diff_b;
  cli::DiffOptions diff_opts;
  CLI::App* diff = app.add_subcommand("diff", "compare two outputs (meshes, images, or folders of frames)");
  diff->add_option("a", diff_a, "reference file or folder")->required();
  diff->add_option("b", diff_b, "file or folder to compare")->required();
  diff->add_option("--fail", diff_opts.fail, "failure threshold (model units / pixel value)")->capture_default_str();
  diff->add_option("--warn", diff_opts.warn, "warning threshold")->capture_default_str();
  diff->add_option("--failpercent", diff_opts.failpercent,
                   "fail only if more than this percent of vertices/pixels exceed --fail")->capture_default_str();
  diff->add_option("--warnpercent", diff_opts.warnpercent,
                   "warn only if more than this percent of vertices/pixels exceed --warn")->capture_default_str();
  diff->add_option("--hardfail", diff_opts.hardfail, "fail if any error exceeds this, whatever --failpercent says");
  diff->add_option("--hardwarn", diff_opts.hardwarn, "warn if any error exceeds this, whatever --warnpercent says");
  diff->add_flag("--json", diff_opts.json, "print a machine-readable JSON report");

  PlanOptions plan_opts;
  bool plan_json = false;
  CLI::App* plan = app.add_subcommand("plan", "print the farm task list of a job: precompute, solve chunks, report merge "
                                              "(docs/FARM.md: Slurm, OpenCue, Deadline, Tractor)");
  plan->add_option("job", job_file, "job file (JSON)")->required();
  plan->add_option("--chunk", plan_opts.chunk, "frames per solve task")->capture_default_str()->check(CLI::PositiveNumber);
  frames_options.push_back(plan->add_option("--frames", plan_opts.frames, "frames to plan (default: the job's)"));
  plan->add_option("--task-threads", plan_opts.threads, "--threads of every task (default: not given, all cores)")
      ->check(CLI::Range(1, 1024));
  plan->add_option("--deform", plan_opts.executable, "the deform executable the tasks run (default: this one)");
  plan->add_flag("--json", plan_json, "JSON instead of tab-separated lines ID, DEPENDS, COMMAND");

  std::string merge_output;
  std::vector<std::string> merge_inputs;
  CLI::App* report = app.add_subcommand("report", "work with run reports");
  report->require_subcommand(1);
  CLI::App* merge = report->add_subcommand("merge", "combine per-chunk reports into one report.json");
  merge->add_option("-o,--output", merge_output, "merged report")->required();
  merge->add_option("reports", merge_inputs, "chunk reports")->required();

  cli::ExportOptions exp_opts;
  CLI::App* exp = app.add_subcommand("export", "write precomputed data: weights (DMAT), anchors, coords (EXR)");
  exp->add_option("what", exp_opts.what, "weights | anchors | coords")
      ->required()
      ->check(CLI::IsMember({"weights", "anchors", "coords"}));
  exp->add_option("job", job_file, "job file (JSON)")->required();
  exp->add_option("-o,--output", exp_opts.output, "output file")->required();
  exp->add_option("--function", exp_opts.function, "coords: index of the coordinate function")->capture_default_str();
  exp->add_option("--resolution", exp_opts.resolution, "coords: longest side of the EXR in pixels")->capture_default_str()
      ->check(CLI::Range(16, 16384));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return with_stdout_checked(app.exit(e));  // --help, --version
    std::fprintf(stderr, "deform: %s\nRun with --help for more information.\n", e.what());
    // A diff's 2 means "the files differ": its usage errors get their own code.
    return diff->parsed() ? cli::kExitDiffUsage : kExitBadJob;
  }
  for (const CLI::Option* o : frames_options)
    if (o->count() > 0 && run_opts.frames.empty() && plan_opts.frames.empty()) {
      // `--frames ""` would otherwise mean "every frame": a farm task with an unset variable must not run them all.
      std::fprintf(stderr, "deform: --frames: the frame spec is empty\n");
      return kExitBadJob;
    }
  set_thread_count(threads);
  if (!max_memory.empty()) set_memory_budget(parse_memory_size(max_memory));
  set_verbosity(quiet ? Verbosity::kQuiet : verbose ? Verbosity::kVerbose : Verbosity::kNormal);
  run_opts.cache_dir = cache_dir;
  exp_opts.cache_dir = cache_dir;
  plan_opts.cache_dir = cache_dir;
  try {
    if (run->parsed() || pre->parsed() || anc->parsed() || sol->parsed())
      return with_stdout_checked(cli::run_command(job_file, run_opts));
    if (val->parsed()) return with_stdout_checked(cli::validate_command(job_file));
    if (diff->parsed()) return with_stdout_checked(cli::diff_command(diff_a, diff_b, diff_opts));
    if (exp->parsed()) return with_stdout_checked(cli::export_command(job_file, exp_opts));
    if (plan->parsed()) return with_stdout_checked(cli::plan_command(job_file, plan_opts, plan_json));
    if (merge->parsed()) return with_stdout_checked(cli::report_merge_command(merge_output, merge_inputs));
  } catch (const Error& e) {
    std::fprintf(stderr, "deform: %s\n", e.what());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "deform: out of memory\n");
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deform: internal error: %s\n", e.what());
    return kExitFailure;
  }
  return kExitBadJob;
}
