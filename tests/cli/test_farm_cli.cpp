// The command line of farm tasks: plan, report merge, frame specs refused up front, usage errors,
// write errors on stdout.
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

#include <sys/prctl.h>

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;
using nlohmann::json;

namespace {
const std::string kData = DEFORM_DATA "/skinning";

std::string hand_job(const fs::path& dir) {
  const json j{{"kind", "skeletal"},
               {"rest", kData + "/hand/rest.obj"},
               {"skeleton", kData + "/hand/skeleton.tgf"},
               {"handles", kData + "/hand/handles.dmat"},
               {"poses", {{"dmat", kData + "/hand/pose.dmat"}}},
               {"output", {{"mesh", "out/hand.####.obj"}, {"report", "out/report.json"}}}};
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(2));
  return path;
}
}  // namespace

TEST_CASE("huge and empty frame specs are refused at once, before any output") {
  const ScratchDir dir("cli-farm-specs");
  const std::string job = hand_job(dir);
  for (const char* spec : {"1-10000000", "1-100000000"}) {
    for (const char* extra : {"", " --dry-run"}) {
      const CliResult r = run_deform("run " + job + " --frames " + spec + extra);
      INFO(spec << extra << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(r.out, "the job does not define (35-"));
      CHECK(r.out.size() < 400);  // one line, not a warning per frame
    }
  }
  const CliResult empty = run_deform("run " + job + " --frames ''");
  CHECK(empty.code == 2);
  CHECK(has(empty.out, "deform: --frames: the frame spec is empty"));
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(run_deform("run " + job + " --frames 1-3 --dry-run").code == 0);
}

TEST_CASE("deform plan prints the task list; report merge combines the chunk reports") {
  const ScratchDir dir("cli-farm-plan");
  const std::string job = hand_job(dir);
  const CliResult p = run_deform("plan " + job + " --chunk 10 --json");
  REQUIRE(p.code == 0);
  const json plan = json::parse(p.out);
  REQUIRE(plan["tasks"].size() == 6);  // precompute, 4 chunks of 34 frames, merge
  CHECK(plan["tasks"][4]["frames"] == "31-34");
  CHECK(plan["tasks"][4]["argv"][0] == DEFORM_EXE);
  // Running the tasks in order gives the sequence and a merged report of every frame.
  for (const auto& t : plan["tasks"]) {
    const CliResult r = run_deform(t["command"].get<std::string>().substr(std::string(DEFORM_EXE).size()));
    INFO(t["command"] << r.out);
    REQUIRE(r.code == 0);
  }
  const json merged = json::parse(deform::read_file_bytes((dir / "out/report.json").string()));
  CHECK(merged["frames"].size() == 34);
  CHECK(merged["merged_from"].size() == 4);
  CHECK(fs::exists(dir / "out/report.0031-0034.json"));
  const CliResult text = run_deform("plan " + job + " --chunk 34");
  CHECK(has(text.out, "\nsolve-0001-0034\tprecompute\t"));
  CHECK(run_deform("plan " + job + " --chunk 0").code == 2);
  const CliResult self = run_deform("report merge -o " + (dir / "out/report.0001-0010.json").string() + " " +
                                    (dir / "out/report.0001-0010.json").string());
  CHECK(self.code == 2);
  CHECK(run_deform("report merge -o x.json " + (dir / "nope.json").string()).code == 2);
}

TEST_CASE("usage errors carry the deform: prefix; diff's have their own code; stdout write errors fail") {
  const CliResult r = run_deform("run");
  CHECK(r.code == 2);
  CHECK(r.out.rfind("deform: ", 0) == 0);
  const CliResult d = run_deform("diff onlyone.obj");
  CHECK(d.code == 5);
  CHECK(d.out.rfind("deform: ", 0) == 0);
  CHECK(run_deform("diff --fail x a.obj b.obj").code == 5);
  CHECK(has(run_deform("--help").out, "5 bad usage"));
  // > /dev/full: the output cannot be written, the exit code says so.
  const ScratchDir dir("cli-farm-full");
  const std::string job = hand_job(dir);
  CHECK(run_deform("--help > /dev/full").code == 1);
  CHECK(run_deform("validate " + job + " > /dev/full").code == 1);
  CHECK(run_deform("plan " + job + " > /dev/full").code == 1);
}

TEST_CASE("frames are the same bytes with transparent huge pages off for the process (THP never)") {
  // main() advises its heap MADV_HUGEPAGE (cli/huge_page_heap.cpp); where THP is "never" that must
  // change nothing. PR_SET_THP_DISABLE makes the kernel treat this process and its children (the
  // shell and deform of popen) as THP "never".
  const ScratchDir dir("cli-farm-thp");
  const std::string job = hand_job(dir);
  REQUIRE(run_deform("-q --cache " + (dir / "cache-thp").string() + " run " + job + " --frames 1-5").code == 0);
  fs::rename(dir / "out", dir / "out-thp");
  REQUIRE(prctl(PR_SET_THP_DISABLE, 1, 0, 0, 0) == 0);
  const CliResult never = run_deform("-q --cache " + (dir / "cache-never").string() + " run " + job + " --frames 1-5");
  prctl(PR_SET_THP_DISABLE, 0, 0, 0, 0);
  REQUIRE(never.code == 0);
  for (int f = 1; f <= 5; ++f) {
    const std::string name = "hand.000" + std::to_string(f) + ".obj";
    INFO(name);
    CHECK(deform::read_file_bytes((dir / "out" / name).string()) == deform::read_file_bytes((dir / "out-thp" / name).string()));
  }
}
