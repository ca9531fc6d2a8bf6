// The `deform` executable: command-line parsing (CLI11) and the one place where errors are caught
// and turned into messages and exit codes (docs/DESIGN.md section 4).
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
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

// Whether standard output was written in full; if not (`> /dev/full`, a closed pipe), says so.
bool stdout_written() {
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return true;
  std::fprintf(stderr, "deform: cannot write to standard output: %s\n", std::strerror(errno));
  return false;
}

// Output that could not be written is a failure, not exit 0.
int with_stdout_checked(int code) { return stdout_written() || code != kExitOk ? code : kExitFailure; }

// Every option's value and every subcommand, as CLI11 fills them.
struct CommandLine {
  CLI::App app{"deform: detail-preserving shape deformation (Weber 2010) as a batch pipeline.\n"
               "Exit codes: 0 ok, 1 failure, 2 bad usage or bad job, 3 some frames failed (if all did: their code),\n"
               "128+N stopped by signal N (143 SIGTERM, 130 SIGINT; temporaries removed);\n"
               "diff: 0 pass, 1 warning, 2 failure, 4 unreadable input, 5 bad usage, 6 diff failed (e.g. its output\n"
               "could not be written).",
               "deform"};
  int threads = 0;
  bool quiet = false, verbose = false;
  std::string cache_dir, max_memory, job_file;
  RunOptions run_opts;
  std::vector<CLI::Option*> frames_options;
  CLI::App *run = nullptr, *pre = nullptr, *anc = nullptr, *sol = nullptr, *val = nullptr;
  std::string diff_a, diff_b;
  cli::DiffOptions diff_opts;
  CLI::App* diff = nullptr;
  PlanOptions plan_opts;
  bool plan_json = false;
  CLI::App* plan = nullptr;
  std::string merge_output;
  std::vector<std::string> merge_inputs;
  CLI::App* merge = nullptr;
  cli::ExportOptions exp_opts;
  CLI::App* exp = nullptr;
  cli::PreviewCliOptions preview_opts;
  CLI::App* preview = nullptr;
};

void add_global_options(CommandLine& c) {
  CLI::App& app = c.app;
  app.set_version_flag("--version", std::string("deform ") + version());
  app.require_subcommand(1);
  app.fallthrough();
  app.add_option("--threads", c.threads, "worker threads (default: all cores); outputs do not depend on it")
      ->check(CLI::Range(0, 1024));
  app.add_flag("-q,--quiet", c.quiet, "print errors only (no progress)");
  app.add_flag("-v,--verbose", c.verbose, "print stage details and cache hits");
  app.add_option("--cache", c.cache_dir, "stage cache folder (default: the job's \"cache\", else out/cache)");
  app.add_option("--max-memory", c.max_memory,
                 "memory to plan for, e.g. 4G or 512M (default: half of the machine's or the cgroup's); a planar "
                 "coordinate matrix beyond half of it is evaluated in blocks of points; outputs do not depend on it")
      ->check([](const std::string& s) {
        return parse_memory_size(s) > 0 ? std::string() : "'" + s + "' is no memory size such as 4G, 512M or 2000000000";
      });
}

CLI::App* add_job_command(CommandLine& c, const char* name, const char* help, Stage stage, bool frames) {
  CLI::App* sub = c.app.add_subcommand(name, help);
  sub->add_option("job", c.job_file, "job file (JSON)")->required();
  if (frames) {
    c.frames_options.push_back(sub->add_option("--frames", c.run_opts.frames,
                                               "frames to solve: 1-100, 1001-1100x2, 1,3,7-9 (within the job's frames)"));
    sub->add_flag("--skip-existing", c.run_opts.skip_existing,
                  "skip frames whose outputs are complete (resume a killed task; docs/FARM.md)");
    sub->add_option("--report", c.run_opts.report,
                    "report file instead of the job's; {frames} becomes FIRST-LAST (one report per farm chunk)");
    sub->add_flag("--no-gltf", c.run_opts.no_gltf,
                  "leave output.gltf unwritten (a farm chunk: the plan's gltf task assembles it; docs/FARM.md)");
    sub->add_flag("--dry-run", c.run_opts.dry_run, "check the job as validate does, print the resolved frames and output paths, write nothing");
  }
  RunOptions* opts = &c.run_opts;
  sub->callback([opts, stage] { opts->last_stage = stage; });
  return sub;
}

void add_job_commands(CommandLine& c) {
  c.run = add_job_command(c, "run", "run the whole pipeline: precompute, anchors, solve every frame", Stage::kSolve, true);
  c.pre = add_job_command(c, "precompute", "stage 1: fields, factorization, coordinates (cached)", Stage::kPrecompute, false);
  c.anc = add_job_command(c, "anchors", "stage 2: example encoding and anchor selection (cached)", Stage::kAnchors, false);
  c.sol = add_job_command(c, "solve", "stage 3: solve frames, reusing cached stages", Stage::kSolve, true);
  c.val = c.app.add_subcommand("validate", "check a job and its inputs without running it");
  c.val->add_option("job", c.job_file, "job file (JSON)")->required();
}

void add_diff_command(CommandLine& c) {
  cli::DiffOptions& o = c.diff_opts;
  CLI::App* diff = c.diff = c.app.add_subcommand("diff", "compare two outputs (meshes, images, or folders of frames)");
  diff->add_option("a", c.diff_a, "reference file or folder")->required();
  diff->add_option("b", c.diff_b, "file or folder to compare")->required();
  diff->add_option("--fail", o.fail, "failure threshold (model units / pixel value)")->capture_default_str();
  diff->add_option("--warn", o.warn, "warning threshold")->capture_default_str();
  diff->add_option("--failpercent", o.failpercent,
                   "fail only if more than this percent of vertices/pixels exceed --fail")->capture_default_str();
  diff->add_option("--warnpercent", o.warnpercent,
                   "warn only if more than this percent of vertices/pixels exceed --warn")->capture_default_str();
  diff->add_option("--hardfail", o.hardfail, "fail if any error exceeds this, whatever --failpercent says");
  diff->add_option("--hardwarn", o.hardwarn, "warn if any error exceeds this, whatever --warnpercent says");
  diff->add_flag("--json", o.json, "print a machine-readable JSON report");
  CLI::Option* image = diff->add_option(
      "--image", o.image_dir,
      "write pictures of the differences into this folder: NAME.diff.exr (|B - A| of an image pair, as idiff -abs), "
      "NAME.diff.ply (mesh B coloured by each vertex's distance to A); the verdict is unchanged");
  diff->add_option("--scale", o.scale, "multiply the difference images by this factor (idiff -scale)")
      ->needs(image)
      ->check([](const std::string& s) {
        double v = 0;
        return CLI::detail::lexical_cast(s, v) && std::isfinite(v) && v > 0 ? std::string()
                                                                           : "'" + s + "' is no positive finite factor";
      });
}

void add_farm_commands(CommandLine& c) {
  CLI::App* plan = c.plan = c.app.add_subcommand(
      "plan", "print the farm task list of a job: precompute, solve chunks, report merge "
              "(docs/FARM.md: Slurm, OpenCue, Deadline, Tractor)");
  plan->add_option("job", c.job_file, "job file (JSON)")->required();
  // Not CLI::PositiveNumber: its message for 0 prints the range of a double, 309 digits.
  plan->add_option("--chunk", c.plan_opts.chunk, "frames per solve task (at least 1)")
      ->capture_default_str()
      ->check([](const std::string& s) {
        int n = 0;
        return CLI::detail::lexical_cast(s, n) && n >= 1 ? std::string() : "'" + s + "' is no number of frames of at least 1";
      });
  c.frames_options.push_back(plan->add_option("--frames", c.plan_opts.frames, "frames to plan (default: the job's)"));
  plan->add_option("--task-threads", c.plan_opts.threads, "--threads of every task (default: not given, all cores)")
      ->check(CLI::Range(1, 1024));
  plan->add_option("--deform", c.plan_opts.executable, "the deform executable the tasks run (default: this one)");
  plan->add_flag("--json", c.plan_json, "JSON instead of tab-separated lines ID, DEPENDS, COMMAND");
  CLI::App* report = c.app.add_subcommand("report", "work with run reports");
  report->require_subcommand(1);
  c.merge = report->add_subcommand("merge", "combine per-chunk reports into one report.json");
  c.merge->add_option("-o,--output", c.merge_output, "merged report")->required();
  c.merge->add_option("reports", c.merge_inputs, "chunk reports")->required();
}

/// "0,3,5" -> {0, 3, 5}; false for anything but a comma-separated list of integers.
bool parse_index_list(const std::string& s, std::vector<int>& out) {
  out.clear();
  size_t begin = 0;
  while (begin <= s.size()) {
    const size_t end = std::min(s.find(',', begin), s.size());
    int v = 0;
    if (!CLI::detail::lexical_cast(s.substr(begin, end - begin), v)) return false;
    out.push_back(v);
    begin = end + 1;
  }
  return !out.empty();
}

void add_export_command(CommandLine& c) {
  CLI::App* exp = c.exp = c.app.add_subcommand(
      "export", "write precomputed data: weights (DMAT, or PLY with vertex colours), anchors, coords (EXR, or pictures "
                "into a folder); derivative: |g'| and arg g' of a planar frame; rest: a skeletal job's rest mesh (a "
                "rig's bind pose); gltf: the written frames as one .glb");
  exp->add_option("what", c.exp_opts.what, "weights | anchors | coords | derivative | rest | gltf")
      ->required()
      ->check(CLI::IsMember({"weights", "anchors", "coords", "derivative", "rest", "gltf"}));
  exp->add_option("job", c.job_file, "job file (JSON)")->required();
  exp->add_option("-o,--output", c.exp_opts.output,
                  "output file; coords: FILE.exr (one function's channels) or a folder of pictures; derivative: a folder")
      ->required();
  std::vector<int>* functions = &c.exp_opts.functions;
  exp->add_option_function<std::string>(
         "--function",
         [functions](const std::string& s) { parse_index_list(s, *functions); },
         "coords: index of the coordinate function, or a list 0,3,5 (pictures into the -o folder)")
      ->default_str("0")
      ->check([](const std::string& s) {
        std::vector<int> v;
        return parse_index_list(s, v) ? std::string() : "'" + s + "' is no function index or list such as 0,3,5";
      });
  cli::ExportOptions* eo = &c.exp_opts;
  exp->add_option_function<int>(
      "--frame", [eo](int f) { eo->has_frame = true, eo->frame = f; },
      "coords (folder): also the pictures over the deformed domain g(Omega) of this frame; derivative: the frame "
      "(default: the first)");
  exp->add_option("--bone", c.exp_opts.bone, "weights -o W.ply: colour this bone's weight (viridis) instead of all bones")
      ->check(CLI::NonNegativeNumber);
  exp->add_option("--frames", c.exp_opts.frames, "gltf: the frames (default: the job's frames)");
  exp->add_option("--resolution", c.exp_opts.resolution, "coords, derivative: longest side of the EXR in pixels")
      ->capture_default_str()
      ->check(CLI::Range(16, 16384));
}

void add_preview_command(CommandLine& c) {
  CLI::App* p = c.preview = c.app.add_subcommand(
      "preview", "PNG pictures of the written frame meshes (software rasterizer, deterministic) and a contact sheet");
  cli::PreviewCliOptions& o = c.preview_opts;
  p->add_option("job", c.job_file, "job file (JSON)")->required();
  p->add_option("--frames", o.frames, "frames to draw (default: the job's frames)");
  p->add_option("-o,--output", o.output, "PNG per frame: a pattern with a frame token, e.g. out/preview.####.png");
  p->add_option("--contact-sheet", o.contact_sheet, "one PNG with every frame in a grid, labelled with frame numbers");
  p->add_option("--size", o.size, "picture size WxH")->capture_default_str();
  p->add_option("--tile", o.tile, "contact sheet tile size WxH")->capture_default_str();
  p->add_option("--shading", o.shading, "flat | gouraud")->capture_default_str()->check(CLI::IsMember({"flat", "gouraud"}));
  p->add_flag("--edges", o.edges, "draw the visible triangle edges");
  p->add_flag("--no-texture", o.no_texture, "planar jobs: do not texture the frames with the source image");
  p->add_flag("--side-by-side", o.side_by_side,
              "-o pictures of a job with a source image: the source and rest cage | the warped frame, its wireframe and mapped cage");
  p->add_option("--colour-by", o.colour_by,
                "none | distance:OTHER (another run's frame meshes, a pattern) | edge-ratio | influence:BONE (skeletal) | "
                "abs-derivative (planar: |f'| = |f_z| of the frame's piecewise-linear map) | distortion (planar: "
                "sigma_max / sigma_min, 1 = conformal; grey where a face flips)")
      ->capture_default_str();
  p->add_option("--camera", o.camera, "AZ,EL[,ZOOM[,X,Y,Z]]: azimuth about +y, elevation (degrees), zoom, target point (default 0,0,1, the rest box centre: along -z)");
  p->add_option("--range", o.range, "LO,HI: the scalar range of the palette (default: each frame's own)");
}

/// Parses the command line; a usage error is printed with its exit code (an exit code < 0: go on).
int parse_command_line(CommandLine& c, int argc, char** argv) {
  try {
    c.app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return with_stdout_checked(c.app.exit(e));  // --help, --version
    std::fprintf(stderr, "deform: %s\nRun with --help for more information.\n", e.what());
    // A diff's 2 means "the files differ": its usage errors get their own code.
    return c.diff->parsed() ? cli::kExitDiffUsage : kExitBadJob;
  }
  for (const CLI::Option* o : c.frames_options)
    if (o->count() > 0 && c.run_opts.frames.empty() && c.plan_opts.frames.empty()) {
      // `--frames ""` would otherwise mean "every frame": a farm task with an unset variable must not run them all.
      std::fprintf(stderr, "deform: --frames: the frame spec is empty\n");
      return kExitBadJob;
    }
  return -1;
}

/// Runs the parsed subcommand; the one place where deform's errors become messages and exit codes.
int run_subcommand(CommandLine& c) {
  set_thread_count(c.threads);
  if (!c.max_memory.empty()) set_memory_budget(parse_memory_size(c.max_memory));
  set_verbosity(c.quiet ? Verbosity::kQuiet : c.verbose ? Verbosity::kVerbose : Verbosity::kNormal);
  c.run_opts.cache_dir = c.cache_dir;
  c.exp_opts.cache_dir = c.cache_dir;
  c.plan_opts.cache_dir = c.cache_dir;
  c.preview_opts.cache_dir = c.cache_dir;
  try {
    if (c.run->parsed() || c.pre->parsed() || c.anc->parsed() || c.sol->parsed())
      return with_stdout_checked(cli::run_command(c.job_file, c.run_opts));
    if (c.val->parsed()) return with_stdout_checked(cli::validate_command(c.job_file));
    if (c.diff->parsed()) {
      // diff's 1 and 2 are verdicts: an output it could not write has a code of its own.
      const int verdict = cli::diff_command(c.diff_a, c.diff_b, c.diff_opts);
      return stdout_written() ? verdict : cli::kExitDiffFailure;
    }
    if (c.exp->parsed()) return with_stdout_checked(cli::export_command(c.job_file, c.exp_opts));
    if (c.preview->parsed()) return with_stdout_checked(cli::preview_command(c.job_file, c.preview_opts));
    if (c.plan->parsed()) return with_stdout_checked(cli::plan_command(c.job_file, c.plan_opts, c.plan_json));
    if (c.merge->parsed()) return with_stdout_checked(cli::report_merge_command(c.merge_output, c.merge_inputs));
  } catch (const Error& e) {
    std::fprintf(stderr, "deform: %s\n", e.what());
    return c.diff->parsed() ? cli::kExitDiffFailure : e.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "deform: out of memory\n");
    return c.diff->parsed() ? cli::kExitDiffFailure : kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deform: internal error: %s\n", e.what());
    return c.diff->parsed() ? cli::kExitDiffFailure : kExitFailure;
  }
  return kExitBadJob;
}

}  // namespace

int main(int argc, char** argv) {
  cli::install_stop_signals();
  cli::use_huge_page_heap();
  CommandLine c;
  add_global_options(c);
  add_job_commands(c);
  add_diff_command(c);
  add_farm_commands(c);
  add_export_command(c);
  add_preview_command(c);
  const int usage = parse_command_line(c, argc, argv);
  if (usage >= 0) return usage;
  return run_subcommand(c);
}
