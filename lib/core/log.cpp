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

Heartbeat::Heartbeat(std::string what, std::chrono::milliseconds interval)
    : what_(std::move(what)), interval_(interval), start_(std::chrono::steady_clock::now()) {
  if (g_verbosity == Verbosity::kQuiet) return;
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!cv_.wait_for(lock, interval_, [this] { return stop_; })) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      std::fprintf(stderr, "deform: %s: still running, %.0f s\n", what_.c_str(), s);
      std::fflush(stderr);
      ++lines_;
    }
  });
}

Heartbeat::~Heartbeat() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  thread_.join();
  if (lines_ > 0) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "deform: %s: done in %.1f s\n", what_.c_str(), s);
  }
}

}  // namespace deform
