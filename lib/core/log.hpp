#pragma once
// Console messages on stderr with a verbosity level, and farm progress lines on stdout.
#include <string>

namespace deform {

enum class Verbosity { kQuiet = 0, kNormal = 1, kVerbose = 2 };

void set_verbosity(Verbosity v);
Verbosity verbosity();

void log_info(const std::string& msg);     ///< shown unless --quiet
void log_verbose(const std::string& msg);  ///< shown with --verbose
void log_warning(const std::string& msg);  ///< always shown, prefixed `warning: `

/// Progress for farm parsers: prints `ALF_PROGRESS NN%` on stdout, flushed, whenever the integer
/// percentage grows (one line per update, never carriage-return bars). Silent with --quiet.
class Progress {
 public:
  explicit Progress(long total) : total_(total) {}
  void advance(long steps = 1);  ///< not thread-safe: call from the coordinating thread

 private:
  long total_, done_ = 0;
  int last_percent_ = -1;
};

}  // namespace deform
