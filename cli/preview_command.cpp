// `deform preview` (commands.hpp): the options checked and handed to the pipeline's preview writer.
#include <cmath>
#include <cstdio>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/preview_output.hpp"

namespace deform::cli {
namespace {

void parse_size(const std::string& text, const std::string& option, int& w, int& h) {
  int a = 0, b = 0, used = 0;
  if (std::sscanf(text.c_str(), "%dx%d%n", &a, &b, &used) != 2 || used != static_cast<int>(text.size()) || a < 1 || b < 1 ||
      a > kMaxPreviewSide || b > kMaxPreviewSide)
    throw InputError("", option + " " + text + ": give WxH, each side 1.." + std::to_string(kMaxPreviewSide) + " pixels");
  w = a;
  h = b;
}

void parse_range(const std::string& text, double& lo, double& hi) {
  int used = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%n", &lo, &hi, &used) != 2 || used != static_cast<int>(text.size()) ||
      !std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    throw InputError("", "--range " + text + ": give LO,HI, finite numbers with LO < HI");
}

}  // namespace

int preview_command(const std::string& job_file, const PreviewCliOptions& options) {
  PreviewRequest r;
  r.frames = options.frames;
  r.output = options.output;
  r.contact_sheet = options.contact_sheet;
  parse_size(options.size, "--size", r.width, r.height);
  parse_size(options.tile, "--tile", r.tile_width, r.tile_height);
  r.shading = options.shading == "flat" ? Shading::kFlat : Shading::kGouraud;
  r.edges = options.edges;
  r.texture = !options.no_texture;
  r.side_by_side = options.side_by_side;
  r.colour_by = options.colour_by;
  if (!options.camera.empty()) {
    std::string why;
    if (!parse_camera_view(options.camera, r.view, why)) throw InputError("", "--camera " + options.camera + ": " + why);
  }
  if (!options.range.empty()) parse_range(options.range, r.range_lo, r.range_hi);
  const Job job = load_job(job_file);
  StageCache cache(options.cache_dir.empty() ? job.cache_dir : options.cache_dir);
  write_job_previews(job, cache, r);
  return kExitOk;
}

}  // namespace deform::cli
