#include <filesystem>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "farm/report_merge.hpp"

namespace fs = std::filesystem;

namespace deform::cli {

int report_merge_command(const std::string& output, const std::vector<std::string>& inputs) {
  // Before reading anything: a FIFO, a device node or a folder at OUT is refused, not replaced.
  check_output_target(output, "report merge -o");
  std::error_code ec;
  for (const auto& in : inputs)
    if (fs::equivalent(in, output, ec))
      throw Error("report merge: the output " + output + " is the input " + in + ": it would be overwritten", kExitBadJob);
  const nlohmann::json merged = merge_reports(inputs);
  write_text_atomic(output, merged.dump(2) + "\n");
  const auto& s = merged["summary"];
  log_info("deform: merged " + std::to_string(inputs.size()) + " reports -> " + output + " (" +
           std::to_string(s["frames"].get<int>()) + " frames: " + std::to_string(s["written"].get<int>()) + " written, " +
           std::to_string(s["skipped"].get<int>()) + " skipped, " + std::to_string(s["failed"].get<int>()) + " failed)");
  return kExitOk;
}

}  // namespace deform::cli
