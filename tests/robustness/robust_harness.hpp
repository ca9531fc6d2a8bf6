#pragma once
// Driving the real deform executable with corrupted inputs and checking the product rule on every run:
// the process exits normally with a documented code, errors start with `deform: ` and name a file,
// no output holds NaN/inf text, no temporary file is left behind, and a refused job (exit 2) writes no
// frame. Cases come from a fixed-seed generator so that every run of the suite sees the same inputs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <atomic>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run_deform.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

namespace robust {

namespace fs = std::filesystem;
using deform_test::ScratchDir;
using deform_test::skimage_image;

/// splitmix64: the same stream on every platform (std distributions are not portable).
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// uniform in [0, n)
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

struct Run {
  int status = -1;  ///< raw wait status of the shell
  int code = -1;    ///< exit code, -1 when the process did not exit normally
  std::string out;  ///< stdout and stderr, interleaved
  std::string args;
};

/// Run `deform ARGS` under `timeout 20` (a hang is exit 124; a signal inside timeout is 128 + n).
inline Run run(const std::string& args) {
  const deform_test::CliResult c = deform_test::run_shell("timeout -k 5 20 " + std::string(DEFORM_EXE) + " -q " + args);
  return {c.status, c.code, c.out, args};
}

/// The bytes of a file the test made or reads; throws (failing the test) if it cannot be read, so
/// that a missing input is never corrupted as if it were an empty file.
inline std::string read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}
inline void write_bytes(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// True if an OBJ's text holds a NaN or infinity (`nan`, `inf` as a number token).
inline bool obj_has_nonfinite(const std::string& text) {
  std::istringstream in(text);
  std::string tok;
  while (in >> tok) {
    const std::string t = lower(tok);
    if (t.find("nan") != std::string::npos || t.find("inf") != std::string::npos) return true;
  }
  return false;
}

/// True if a report (diff text or JSON) prints a NaN or infinite figure: a token `nan`, `-nan`,
/// `inf`, `infinity` once quotes and punctuation are stripped (labels such as "NaN vertices" are words
/// followed by more text, not figures; they are told apart by the neighbouring token).
inline bool report_has_nonfinite(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> toks;
  for (std::string t; in >> t;) {
    std::string u;
    for (char c : lower(t))
      if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_') u += c;
    toks.push_back(u);
  }
  for (std::size_t i = 0; i < toks.size(); ++i) {
    const std::string& t = toks[i];
    if (t != "nan" && t != "-nan" && t != "inf" && t != "-inf" && t != "infinity") continue;
    if (i + 1 < toks.size() && (toks[i + 1] == "vertices" || toks[i + 1] == "pixels" || toks[i + 1] == "count")) continue;
    return true;
  }
  return false;
}

/// Last line of the output that starts with `deform: ` (the error the CLI prints), or "".
inline std::string error_line(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("deform: ", 0) == 0) last = line;
  return last;
}

enum class Command { kJob, kDiff };

/// The checks of the product rule on one run. `names`: file names of which the message must name one
/// (job file, the corrupted input); `outdir`: the folder the run may write into.
inline void check_run(const Run& r, Command command, const std::vector<std::string>& names,
                      const fs::path& outdir) {
  INFO("deform " << r.args << "\n--- output:\n" << r.out.substr(0, 2000));
  REQUIRE(WIFEXITED(r.status));  // `timeout`'s own exit also arrives here as a code
  const std::vector<int> allowed = command == Command::kDiff ? std::vector<int>{0, 1, 2, 4}
                                                             : std::vector<int>{0, 1, 2, 3};
  CHECK(std::find(allowed.begin(), allowed.end(), r.code) != allowed.end());
  CHECK(r.out.find("internal error") == std::string::npos);
  // diff reports an unreadable input in its report (text or --json), naming the file.
  if (command == Command::kDiff && r.code == 4) {
    bool named = names.empty();
    for (const auto& n : names) named = named || r.out.find(n) != std::string::npos;
    CHECK(named);
  }
  // A bad command line (CLI11's "Run with --help") names an option, not a file.
  const bool usage = r.out.find("Run with --help") != std::string::npos;
  if (command == Command::kJob && (r.code == 1 || r.code == 2) && !usage) {
    const std::string line = error_line(r.out);
    CHECK_FALSE(line.empty());
    bool named = names.empty();
    for (const auto& n : names) named = named || line.find(n) != std::string::npos;
    CHECK(named);
  }
  if (outdir.empty() || !fs::exists(outdir)) return;
  for (const auto& e : fs::recursive_directory_iterator(outdir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    INFO("output file " << e.path().string());
    CHECK(name.find(".tmp-") == std::string::npos);
    const std::string ext = lower(e.path().extension().string());
    if (ext == ".obj") CHECK_FALSE(obj_has_nonfinite(read_bytes(e.path())));
    if (r.code == 2 && command == Command::kJob)
      CHECK_FALSE((ext == ".obj" || ext == ".exr" || ext == ".ply"));
  }
}

/// Write `j` as dir/job.json (dir/out removed first) and run `deform COMMAND dir/job.json`, checked by
/// the product rule (check_run: errors name job.json, nothing half-written in dir/out).
inline Run run_job_json(const fs::path& dir, const nlohmann::json& j, const std::string& command) {
  fs::remove_all(dir / "out");
  write_bytes(dir / "job.json", j.dump(1));
  const Run r = run(command + " " + (dir / "job.json").string());
  check_run(r, Command::kJob, {"job.json"}, dir / "out");
  return r;
}

/// `deform validate` of `j` exits 2 with an error at the JSON pointer `path` of job.json.
inline void check_refused(const fs::path& dir, const nlohmann::json& j, const std::string& path) {
  const Run r = run_job_json(dir, j, "validate");
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(deform_test::has(error_line(r.out), "job.json: " + path + ":"));
}

/// One run of a batch: what it tries, the command line, the names its error may give, its output
/// folder and the exit codes it may end with (empty: any code the rule allows).
struct Case {
  std::string what;
  std::string args;
  std::vector<std::string> names;
  fs::path outdir;
  Command command = Command::kJob;
  std::vector<int> expect;
};

/// Run every case, two processes at a time (each run is dominated by the executable's start-up,
/// about 0.3 s of loading shared libraries), then check each one in order.
inline std::vector<Run> run_cases(const std::vector<Case>& cases, int workers = 2) {
  std::vector<Run> runs(cases.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < cases.size();) runs[i] = run(cases[i].args);
    });
  for (auto& t : pool) t.join();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO(cases[i].what);
    check_run(runs[i], cases[i].command, cases[i].names, cases[i].outdir);
    if (!cases[i].expect.empty()) {
      INFO("deform " << runs[i].args << "\n" << runs[i].out.substr(0, 2000));
      CHECK(std::find(cases[i].expect.begin(), cases[i].expect.end(), runs[i].code) != cases[i].expect.end());
    }
  }
  return runs;
}

// ---- byte-level corruption ----

/// Offsets at which to truncate a file of `size` bytes: the first bytes, the last bytes, and `random`
/// others spread by the generator.
inline std::vector<std::size_t> cut_offsets(std::size_t size, Rng& rng, int random) {
  std::vector<std::size_t> o = {0, 1, 2, 3, 7, 16};
  if (size > 2) { o.push_back(size / 2); o.push_back(size - 1); o.push_back(size - 2); }
  for (int i = 0; i < random; ++i) o.push_back(rng.below(size));
  std::sort(o.begin(), o.end());
  o.erase(std::unique(o.begin(), o.end()), o.end());
  o.erase(std::remove_if(o.begin(), o.end(), [&](std::size_t x) { return x >= size; }), o.end());
  return o;
}

inline std::string flip_bytes(std::string s, Rng& rng, int count) {
  for (int i = 0; i < count && !s.empty(); ++i) s[rng.below(s.size())] = static_cast<char>(rng.next() & 0xff);
  return s;
}

/// Replace the `which`-th whitespace-separated token of a random line (of `prefix` if given) by `tok`.
inline std::string replace_token(const std::string& text, Rng& rng, const std::string& tok,
                                 const std::string& prefix = "") {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  std::vector<std::size_t> cand;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if ((prefix.empty() || lines[i].rfind(prefix, 0) == 0) && !lines[i].empty()) cand.push_back(i);
  if (cand.empty()) return text;
  std::string& line = lines[cand[rng.below(cand.size())]];
  std::vector<std::string> toks;
  std::istringstream ls(line);
  std::string t;
  while (ls >> t) toks.push_back(t);
  std::size_t k = prefix.empty() ? rng.below(toks.size()) : 1 + rng.below(toks.size() > 1 ? toks.size() - 1 : 1);
  if (k >= toks.size()) k = toks.size() - 1;
  toks[k] = tok;
  line.clear();
  for (std::size_t i = 0; i < toks.size(); ++i) line += (i ? " " : "") + toks[i];
  std::string outs;
  for (const auto& x : lines) outs += x + "\n";
  return outs;
}

inline std::string to_crlf(const std::string& s) {
  std::string o;
  for (char c : s) { if (c == '\n') o += '\r'; o += c; }
  return o;
}

inline std::string insert_empty_lines(const std::string& s, Rng& rng, int count) {
  std::string o = s;
  for (int i = 0; i < count; ++i) {
    std::size_t at = o.find('\n', rng.below(o.size()));
    if (at == std::string::npos) at = o.size() - 1;
    o.insert(at + 1, "\n\n");
  }
  return o;
}

/// The token replacements every text format is tried with.
inline const std::vector<std::string>& bad_tokens() {
  static const std::vector<std::string> t = {"nan", "inf", "-inf", "1e400", "-1e400", "-0", "NaN",
                                             "99999999999999999999", "2147483648", "-2147483649",
                                             "-1", "-7", "0", "1e-320", "0x10", "abc", ""};
  return t;
}

}  // namespace robust
