#include <cstdio>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/validate_job.hpp"

namespace deform::cli {

int validate_command(const std::string& job_file) {
  const Job job = load_job(job_file);
  const nlohmann::json r = validate_job(job);
  for (const auto& w : r["warnings"]) log_warning(w.get<std::string>());
  std::printf("%s: valid %s job\n%s\n", job_file.c_str(), job.kind.c_str(), r.dump(2).c_str());
  return kExitOk;
}

}  // namespace deform::cli
