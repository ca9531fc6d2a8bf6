#pragma once
// Running the deform executable (or any shell command) from a test: exit code and captured output.
// For the test folders that test the whole tool (they define DEFORM_EXE, see CMakeLists.txt).
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace deform_test {

struct CliResult {
  int status = -1;  ///< raw wait status of the shell
  int code = -1;    ///< exit code, -1 when the process did not exit normally
  std::string out;  ///< stdout and stderr, interleaved
};

/// Run `command` through the shell, its stderr merged into its stdout.
inline CliResult run_shell(const std::string& command) {
  CliResult r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  r.status = pclose(p);
  r.code = WIFEXITED(r.status) ? WEXITSTATUS(r.status) : -1;
  return r;
}

#ifdef DEFORM_EXE
/// Run `deform ARGS`.
inline CliResult run_deform(const std::string& args) { return run_shell(std::string(DEFORM_EXE) + " " + args); }
#endif

inline bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace deform_test
