#include "core/memory_budget.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace deform {
namespace {

// A cgroup limit file's value in bytes, or +inf for "max", a missing file or a non-number.
double cgroup_limit(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return HUGE_VAL;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && v > 0 ? v : HUGE_VAL;
}

// The cgroup v2 limit of this process's own group ("0::/PATH" in /proc/self/cgroup), and of the
// groups above it: a Slurm job step sits in a group below the job's, whose memory.max holds --mem.
double own_cgroup_limit() {
  std::ifstream in("/proc/self/cgroup");
  std::string line, path;
  while (std::getline(in, line))
    if (line.rfind("0::", 0) == 0) path = line.substr(3);
  double limit = HUGE_VAL;
  while (!path.empty() && path != "/") {
    limit = std::min(limit, cgroup_limit(("/sys/fs/cgroup" + path + "/memory.max").c_str()));
    const size_t up = path.find_last_of('/');
    if (up == std::string::npos) break;
    path.erase(up);
  }
  return limit;
}

}  // namespace

double parse_memory_size(const std::string& text) {
  const char* s = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || !(v > 0) || !std::isfinite(v)) return -1;
  std::string unit(end);
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (!unit.empty() && std::string("KMGT").find(unit[0]) != std::string::npos) {
    scale = std::pow(1024.0, 1 + static_cast<double>(std::string("KMGT").find(unit[0])));
    unit.erase(0, 1);
    if (unit == "IB" || unit == "B") unit.clear();
  } else if (unit == "B") {
    unit.clear();
  }
  if (!unit.empty()) return -1;
  const double bytes = v * scale;
  return bytes >= 1 ? std::floor(bytes) : -1;
}

double available_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  double bytes = pages > 0 && page > 0 ? double(pages) * double(page) : 8e9;  // 8 GB if unknown
  bytes = std::min(bytes, own_cgroup_limit());
  bytes = std::min(bytes, cgroup_limit("/sys/fs/cgroup/memory.max"));  // a container's own root
  bytes = std::min(bytes, cgroup_limit("/sys/fs/cgroup/memory/memory.limit_in_bytes"));
  return bytes;
}

double default_memory_budget() { return 0.5 * available_memory_bytes(); }

namespace {
std::atomic<double> g_budget{0};
}  // namespace

void set_memory_budget(double bytes) { g_budget = bytes > 0 ? bytes : 0; }

double memory_budget() {
  const double b = g_budget;
  return b > 0 ? b : default_memory_budget();
}

}  // namespace deform
