// The plan's text form with hostile paths (issue 17): every argument is shell-quoted so that bash
// reads it back unchanged, and a newline or a tab in a path breaks neither the one line per task nor
// its tab-separated fields (`# cache:` included), which slurm-submit relies on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "farm/farm_plan.hpp"
#include "pipeline/pipeline_fixtures.hpp"

using namespace deform;
namespace fs = std::filesystem;

namespace {
// What bash makes of `quoted` as one word.
std::string bash_reads(const std::string& quoted) {
  const std::string cmd = "bash -c " + shell_quote("printf %s " + quoted);
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[256];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}
}  // namespace

TEST_CASE("shell_quote: bash reads every argument back unchanged; control characters as $'\\NNN'") {
  CHECK(shell_quote("a\nb") == "$'a\\012b'");
  CHECK(shell_quote("tab\there") == "$'tab\\011here'");
  CHECK(shell_quote("it's\n\\") == "$'it\\'s\\012\\\\'");
  CHECK(shell_quote("it's a b") == "'it'\\''s a b'");  // no control character: POSIX quotes as before
  for (const std::string& s : {std::string("/shot a'b \"c\" $(touch X) `touch X` ;x\ttab\nnl/job.json"),
                               std::string("\x01\x7f\r\n\\'$'"), std::string("caf\xc3\xa9 \\n"), std::string("")}) {
    INFO(shell_quote(s));
    const std::string q = shell_quote(s);
    CHECK(q.find('\n') == std::string::npos);
    CHECK(q.find('\t') == std::string::npos);
    CHECK(bash_reads(q) == s);
  }
}

TEST_CASE("plan text with a newline and a tab in the job's folder: one line per task, a whole # cache line") {
  const fs::path dir = deform_test::fresh_dir("farm-plan-hostile") / "shot\tA\nB";
  fs::create_directories(dir);
  const nlohmann::json j{{"kind", "skeletal"},
                         {"rest", deform_test::kCyl + "/rest.obj"},
                         {"skeleton", deform_test::kCyl + "/skeleton.tgf"},
                         {"handles", deform_test::kCyl + "/handles.dmat"},
                         {"poses", {{"dmat", deform_test::kCyl + "/pose_target.dmat"}, {"ramp", 12}}},
                         {"method", "lbs"},
                         {"root", 1},
                         {"output", {{"mesh", "out/cyl.####.obj"}, {"report", "out/report.json"}}}};
  PlanOptions o;
  o.chunk = 5;
  o.executable = "/opt/deform/bin/deform";
  const FarmPlan plan = plan_job(deform_test::write_and_load(dir, j), o);
  const std::string text = plan_to_text(plan);
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == 4 + plan.tasks.size());  // 4 comment lines, then the tasks
  REQUIRE(plan.cache_dir.find("shot\tA\nB") != std::string::npos);
  CHECK(lines[2] == "# cache: " + shell_quote(plan.cache_dir));
  CHECK(bash_reads(lines[2].substr(9)) == plan.cache_dir);
  for (size_t i = 0; i < plan.tasks.size(); ++i) {
    const std::string& line = lines[4 + i];
    INFO(line);
    CHECK(std::count(line.begin(), line.end(), '\t') == 2);
    CHECK(line.rfind(plan.tasks[i].id + "\t", 0) == 0);
  }
}
