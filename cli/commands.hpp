#pragma once
// The `deform` subcommands; each returns the process exit code. Errors propagate to main().
#include <limits>
#include <string>
#include <vector>

#include "farm/farm_plan.hpp"
#include "pipeline/run_job.hpp"

namespace deform::cli {

/// `deform run|precompute|anchors|solve JOB`
int run_command(const std::string& job_file, const RunOptions& options);
/// `deform validate JOB`: parse and check the job and its inputs, report conditioning; no outputs.
int validate_command(const std::string& job_file);

struct DiffOptions {
  double fail = 1e-6, warn = 1e-6, failpercent = 0, warnpercent = 0;  // idiff's defaults
  double hardfail = std::numeric_limits<double>::infinity(), hardwarn = std::numeric_limits<double>::infinity();
  bool json = false;
  std::string image_dir;  ///< --image: folder of the difference pictures (diff/diff_pictures.hpp); empty = none
  double scale = 1.0;     ///< --scale: factor of the difference images (idiff -scale)
};
/// `deform diff A B`: exit 0 pass, 1 warning, 2 failure, 4 unreadable input (5 bad usage and 6 a
/// failure of diff itself: main() returns those).
int diff_command(const std::string& a, const std::string& b, const DiffOptions& options);

struct ExportOptions {
  std::string what;  ///< weights | anchors | coords | rest | gltf | derivative
  std::string output;
  std::vector<int> functions{0};  ///< coords: the coordinate function indices (--function 0,3,5)
  bool has_frame = false;         ///< coords, derivative: --frame given
  int frame = 0;                  ///< coords: pictures on g(Omega) of this frame too; derivative: g' of it
  int bone = -1;                  ///< weights -o W.ply: the one bone coloured, -1 all
  int resolution = 512;
  std::string cache_dir;
  std::string frames;  ///< gltf: frame spec; empty = the job's frames
};
/// `deform plan JOB --chunk N [--json]`: the farm task list (docs/FARM.md).
int plan_command(const std::string& job_file, PlanOptions options, bool json);

/// `deform report merge -o OUT REPORT...`: per-chunk reports combined into one.
int report_merge_command(const std::string& output, const std::vector<std::string>& inputs);

/// Back the heap's large blocks with transparent huge pages where the kernel offers them (one
/// fault per 2 MB instead of per 4 KB; cli/huge_page_heap.cpp says why). Call at the start of
/// main(); harmless where THP is off. Outputs do not depend on it.
void use_huge_page_heap();

/// Block SIGTERM/SIGINT in every thread and handle them on one thread: remove the temporaries being
/// written, exit 128 + signal. Call first in main(), before any thread starts.
void install_stop_signals();

/// Exit code of a `deform diff` usage error: distinct from 2, which diff returns for a real difference.
constexpr int kExitDiffUsage = 5;
/// Exit code of a `deform diff` that could not finish (its output could not be written, or an error
/// that is no verdict): distinct from its verdicts, since 1 means "warning".
constexpr int kExitDiffFailure = 6;

/// `deform preview JOB`'s options as typed (parsed and checked by preview_command).
struct PreviewCliOptions {
  std::string frames, output, contact_sheet, cache_dir;
  std::string size = "1024x1024", tile = "256x256";  ///< WxH
  std::string shading = "gouraud";                    ///< flat | gouraud
  bool edges = false, no_texture = false, side_by_side = false;
  std::string colour_by = "none";
  std::string camera;                                 ///< AZ,EL[,ZOOM]; "" = 0,0,1
  std::string range;                                  ///< LO,HI; "" = each frame's own
};
/// `deform preview JOB [-o PATTERN] [--contact-sheet FILE] ...`: PNG pictures of the written frames.
int preview_command(const std::string& job_file, const PreviewCliOptions& options);

/// `deform export weights|anchors|coords|rest|gltf|derivative JOB -o FILE`
int export_command(const std::string& job_file, const ExportOptions& options);

}  // namespace deform::cli
