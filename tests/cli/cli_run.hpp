#pragma once
// Running the deform executable from a test: exit code and captured output.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

struct CliResult {
  int code = -1;
  std::string out;  ///< stdout and stderr, interleaved
};

inline CliResult run_deform(const std::string& args) {
  CliResult r;
  const std::string cmd = std::string(DEFORM_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
