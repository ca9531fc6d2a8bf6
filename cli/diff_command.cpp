#include <cstdio>

#include "cli/commands.hpp"
#include "diff/diff_verdict.hpp"

namespace deform::cli {

int diff_command(const std::string& a, const std::string& b, const DiffOptions& options) {
  DiffThresholds t;
  t.fail = options.fail;
  t.warn = options.warn;
  t.failpercent = options.failpercent;
  t.warnpercent = options.warnpercent;
  t.hardfail = options.hardfail;
  t.hardwarn = options.hardwarn;
  const DiffReport report = diff_paths(a, b, t);
  if (options.json) std::printf("%s\n", to_json(report).dump(2).c_str());
  else std::printf("%s", to_text(report).c_str());
  return report.exit_code();
}

}  // namespace deform::cli
