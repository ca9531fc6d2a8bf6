#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/export_data.hpp"

namespace deform::cli {

int export_command(const std::string& job_file, const ExportOptions& options) {
  const Job job = load_job(job_file);
  StageCache cache(options.cache_dir.empty() ? job.cache_dir : options.cache_dir);
  ExportRequest request;
  request.what = options.what;
  request.path = options.output;
  request.function = options.function;
  request.resolution = options.resolution;
  request.frames = options.frames;
  export_job_data(job, cache, request);
  log_info("wrote " + options.output);
  return kExitOk;
}

}  // namespace deform::cli
