#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/export_data.hpp"

namespace deform::cli {

int export_command(const std::string& job_file, const ExportOptions& options) {
  const Job job = load_job(job_file);
  // options of one export only are refused elsewhere, not ignored
  if (options.bone >= 0 && options.what != "weights")
    throw JobError(job.file, "", "--bone belongs to export weights, not export " + options.what);
  if (options.has_frame && options.what != "coords" && options.what != "derivative")
    throw JobError(job.file, "", "--frame belongs to export coords and export derivative, not export " + options.what);
  if (options.functions.size() != 1 && options.what != "coords")
    throw JobError(job.file, "", "a list of --function belongs to export coords, not export " + options.what);
  StageCache cache(options.cache_dir.empty() ? job.cache_dir : options.cache_dir);
  ExportRequest request;
  request.what = options.what;
  request.path = options.output;
  request.function = options.functions.front();
  request.functions = options.functions;
  request.has_frame = options.has_frame;
  request.frame = options.frame;
  request.bone = options.bone;
  request.resolution = options.resolution;
  request.frames = options.frames;
  export_job_data(job, cache, request);
  log_info("wrote " + options.output);
  return kExitOk;
}

}  // namespace deform::cli
