#pragma once
// Timings for reports: wall-clock milliseconds since a point, and the calling thread's CPU time.
#include <chrono>

namespace deform {

/// Milliseconds of wall-clock time since `t` (steady clock).
inline double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

/// CPU time of the calling thread, ms: with --threads 1 the whole solve runs there, and unlike wall
/// time it does not grow when other processes take the cores (benchmarks on a shared machine).
double thread_cpu_ms();

}  // namespace deform
