#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "farm/farm_plan.hpp"

namespace deform::cli {

int plan_command(const std::string& job_file, PlanOptions options, bool json) {
  const Job job = load_job(job_file);
  if (options.executable.empty()) {
    // The tasks run this very executable (farm nodes see it on the shared storage).
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    options.executable = ec ? "deform" : self.string();
  }
  const FarmPlan plan = plan_job(job, options);
  if (json) std::printf("%s\n", plan_to_json(plan).dump(2).c_str());
  else std::printf("%s", plan_to_text(plan).c_str());
  return kExitOk;
}

}  // namespace deform::cli
