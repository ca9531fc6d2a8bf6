// Issue 17's smaller CLI findings: a one-chunk plan runs through its own tasks, `plan --chunk 0` is
// refused in one short line, `run --dry-run` refuses what `run` refuses, and `deform diff` that
// cannot write its output has a code of its own (not 1, its "warning").
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_deform.hpp"
#include "core/atomic_file.hpp"

namespace fs = std::filesystem;
using deform_test::fresh_dir;
using deform_test::CliResult;
using deform_test::run_deform;
using deform_test::has;
using nlohmann::json;

namespace {
const std::string kHand = DEFORM_DATA "/skinning/hand";

json hand_job() {
  return json{{"kind", "skeletal"},
              {"rest", kHand + "/rest.obj"},
              {"skeleton", kHand + "/skeleton.tgf"},
              {"handles", kHand + "/handles.dmat"},
              {"poses", {{"dmat", kHand + "/pose.dmat"}}},
              {"output", {{"mesh", "out/hand.####.obj"}, {"report", "out/report.{frames}.json"}}}};
}
std::string write_job(const fs::path& dir, const json& j, const std::string& name = "job.json") {
  const std::string path = (dir / name).string();
  deform::write_text_atomic(path, j.dump(2));
  return path;
}
// Runs every task of `deform plan ARGS --json` in order; returns the plan.
json run_plan(const std::string& args) {
  const CliResult p = run_deform("plan " + args + " --json");
  INFO(p.out);
  REQUIRE(p.code == 0);
  const json plan = json::parse(p.out);
  for (const auto& t : plan["tasks"]) {
    const CliResult r = run_deform("-q " + t["command"].get<std::string>().substr(std::string(DEFORM_EXE).size()));
    INFO(t["id"] << ": " << r.out);
    REQUIRE(r.code == 0);
  }
  return plan;
}
}  // namespace

TEST_CASE("a one-chunk plan with report.{frames}.json runs through every task, its report the job's") {
  const fs::path dir = fresh_dir("cli-refusals-one-chunk");
  const std::string job = write_job(dir, hand_job());
  // One chunk of every frame (--chunk beyond the frame count), then a --frames range within one chunk.
  const json all = run_plan(job + " --chunk 40");
  const std::string report = (dir / "out/report.0001-0034.json").string();
  CHECK(all["report"] == report);
  for (const auto& t : all["tasks"]) CHECK(t["kind"] != "merge");
  const json r = json::parse(deform::read_file_bytes(report));
  CHECK(r["frames"].size() == 34);
  const json some = run_plan(job + " --chunk 10 --frames 3-7");
  CHECK(some["report"] == (dir / "out/report.0003-0007.json").string());
  CHECK(json::parse(deform::read_file_bytes(some["report"].get<std::string>()))["frames"].size() == 5);
  // Two chunks still merge into the job's report.
  const json two = run_plan(job + " --chunk 20");
  CHECK(two["tasks"].back()["kind"] == "merge");
  const json merged = json::parse(deform::read_file_bytes(report));
  CHECK(merged["merged_from"].size() == 2);
  CHECK(merged["frames"].size() == 34);
}

TEST_CASE("plan --chunk below 1 is refused with exit 2 in one short line") {
  const fs::path dir = fresh_dir("cli-refusals-chunk");
  const std::string job = write_job(dir, hand_job());
  for (const char* chunk : {"0", "-0", "=0", "0x0", "-3"}) {
    const CliResult r = run_deform("plan " + job + " --chunk" + (chunk[0] == '=' ? "" : " ") + chunk);
    INFO(chunk << ": " << r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, "--chunk: "));
    CHECK(r.out.size() < 200);  // not the 309 digits of a double's range
  }
  CHECK(run_deform("plan " + job + " --chunk 1").code == 0);
}

TEST_CASE("run --dry-run refuses what run refuses before its first frame, with the same message") {
  const fs::path dir = fresh_dir("cli-refusals-dry-run");
  json bad_root = hand_job();
  bad_root["root"] = 99;
  deform::write_text_atomic((dir / "junk.obj").string(), "garbage\n");
  json bad_mesh = hand_job();
  bad_mesh["rest"] = (dir / "junk.obj").string();
  for (const auto& [name, j] : {std::pair<std::string, json>{"root.json", bad_root}, {"mesh.json", bad_mesh}}) {
    const std::string job = write_job(dir, j, name);
    const CliResult run = run_deform("-q run " + job + " --frames 1");
    const CliResult dry = run_deform("run " + job + " --frames 1 --dry-run");
    INFO(name << ": run: " << run.out << "dry run: " << dry.out);
    CHECK(run.code == 2);
    CHECK(dry.code == run.code);
    CHECK(dry.out == run.out);
  }
  CHECK_FALSE(fs::exists(dir / "out"));
  const std::string good = write_job(dir, hand_job());
  const CliResult ok = run_deform("run " + good + " --frames 2 --dry-run");
  CHECK(ok.code == 0);
  CHECK(has(ok.out, "frame 2: " + (dir / "out/hand.0002.obj").string()));
  CHECK_FALSE(fs::exists(dir / "out"));
}

TEST_CASE("deform diff that cannot write its output exits 6, not 1 (its warning)") {
  const fs::path dir = fresh_dir("cli-refusals-diff");
  REQUIRE(run_deform("-q run " + write_job(dir, hand_job()) + " --frames 1-2").code == 0);
  const std::string a = (dir / "out/hand.0001.obj").string(), b = (dir / "out/hand.0002.obj").string();
  CHECK(run_deform("diff " + a + " " + a + " > /dev/null").code == 0);
  // Standard output (and so stderr, run_deform's 2>&1) on /dev/full: the shell opens it, nothing replaces it.
  for (const std::string& pair : {a + " " + a, a + " " + b, "--json " + a + " " + b}) {
    const CliResult r = run_deform("diff " + pair + " > /dev/full");
    INFO(pair << ": " << r.out);
    CHECK(r.code == 6);
  }
  CHECK(has(run_deform("--help").out, "6 diff failed"));
}
