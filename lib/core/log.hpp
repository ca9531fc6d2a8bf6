#pragma once
// Console messages on stderr with a verbosity level, and farm progress lines on stdout.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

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

/// Progress lines during a long step that has no steps to count (a precompute: a factorization, the
/// harmonic fields of a 2M-vertex mesh took 7 minutes without a line): while it lives, a background
/// thread logs `deform: <what>: still running, N s` (stderr, unless --quiet) every `interval`, and
/// the destructor logs `deform: <what>: done in N s` if at least one such line was printed. A farm
/// parser or a user watching the task's log then sees the task is alive and what it is doing.
class Heartbeat {
 public:
  explicit Heartbeat(std::string what, std::chrono::milliseconds interval = std::chrono::seconds(15));
  ~Heartbeat();
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;
  int lines() const { return lines_; }  ///< "still running" lines printed so far

 private:
  std::string what_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::atomic<int> lines_{0};
  std::thread thread_;
};

}  // namespace deform
