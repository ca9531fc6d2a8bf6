#pragma once
// Clocks and the median of the C++ benchmarks. CPU time is the whole process's (all threads, user +
// system): a shared machine's load disturbs it less than wall time, and wall >= cpu / threads is the
// attainable speed.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace bench {

/// Wall-clock seconds (steady clock).
inline double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// CPU seconds of the process so far.
inline double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// Median of the samples (the upper one of an even count). @param t  at least one sample
inline double median(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace bench
