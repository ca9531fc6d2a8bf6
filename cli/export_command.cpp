#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/export_data.hpp"
#include "pipeline/skeletal_anchors.hpp"

namespace deform::cli {

int export_command(const std::string& job_file, const ExportOptions& options) {
  const Job job = load_job(job_file);
  StageCache cache(options.cache_dir.empty() ? job.cache_dir : options.cache_dir);
  if (options.what == "weights") {
    export_weights(job, cache, options.output);
  } else if (options.what == "coords") {
    export_coordinate_function(job, options.function, options.resolution, options.output);
  } else {
    export_anchors(job, cache, options.output);
  }
  log_info("wrote " + options.output);
  return kExitOk;
}

}  // namespace deform::cli
