#include "core/log.hpp"

#include <algorithm>
#include <cstdio>

namespace deform {
namespace {
Verbosity g_verbosity = Verbosity::kNormal;
}

void set_verbosity(Verbosity v) { g_verbosity = v; }
Verbosity verbosity() { return g_verbosity; }

void log_info(const std::string& msg) {
  if (g_verbosity >= Verbosity::kNormal) std::fprintf(stderr, "%s\n", msg.c_str());
}
void log_verbose(const std::string& msg) {
  if (g_verbosity >= Verbosity::kVerbose) std::fprintf(stderr, "%s\n", msg.c_str());
}
void log_warning(const std::string& msg) { std::fprintf(stderr, "warning: %s\n", msg.c_str()); }

void Progress::advance(long steps) {
  done_ += steps;
  if (g_verbosity == Verbosity::kQuiet || total_ <= 0) return;
  const int percent = static_cast<int>(100 * std::min(done_, total_) / total_);
  if (percent > last_percent_) {
    last_percent_ = percent;
    std::printf("ALF_PROGRESS %d%%\n", percent);
    std::fflush(stdout);
  }
}

}  // namespace deform
