// Farm support: the task plan, per-chunk reports and their merge, frames that throw anything, the
// completeness check of --skip-existing, and the checks validate shares with run.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "farm/farm_plan.hpp"
#include "stage_cache/frame_manifest.hpp"
#include "pipeline/export_data.hpp"
#include "pipeline/job_checks.hpp"
#include "farm/report_merge.hpp"
#include "pipeline/run_job.hpp"
#include "pipeline/pipeline_fixtures.hpp"
#include "pipeline/validate_job.hpp"

using namespace deform;
using nlohmann::json;
namespace fs = std::filesystem;
using deform_test::ScratchDir;
using deform_test::kCyl;
using deform_test::write_and_load;

namespace {
// The cylinder through `frames` frames of a ramp to its target pose.
json cylinder_job(int frames) {
  return json{{"kind", "skeletal"},
              {"rest", kCyl + "/rest.obj"},
              {"skeleton", kCyl + "/skeleton.tgf"},
              {"handles", kCyl + "/handles.dmat"},
              {"poses", {{"dmat", kCyl + "/pose_target.dmat"}, {"ramp", frames}}},
              {"method", "lbs"},
              {"root", 1},
              {"output", {{"mesh", "out/cyl.####.obj"}, {"report", "out/report.json"}}}};
}
}  // namespace

TEST_CASE("the plan: precompute, one solve task per chunk after it, a merge after them all") {
  const ScratchDir dir("farm-plan");
  const Job job = write_and_load(dir, cylinder_job(12));
  PlanOptions o;
  o.chunk = 5;
  o.executable = "/opt/deform/bin/deform";
  o.threads = 2;
  const FarmPlan plan = plan_job(job, o);
  REQUIRE(plan.tasks.size() == 5);  // precompute, 1-5, 6-10, 11-12, merge
  CHECK(plan.tasks[0].id == "precompute");
  CHECK(plan.tasks[0].depends_on.empty());
  const std::string jobfile = (dir / "job.json").string(), cache = (dir / "out/cache").string();
  CHECK(plan.tasks[0].argv ==
        std::vector<std::string>{o.executable, "--cache", cache, "--threads", "2", "precompute", jobfile});
  CHECK(plan.tasks[3].id == "solve-0011-0012");
  CHECK(plan.tasks[3].frames == "11-12");
  CHECK(plan.tasks[3].depends_on == std::vector<std::string>{"precompute"});
  const std::string r3 = (dir / "out/report.0011-0012.json").string();
  CHECK(plan.tasks[3].argv == std::vector<std::string>{o.executable, "--cache", cache, "--threads", "2", "solve", jobfile,
                                                       "--frames", "11-12", "--skip-existing", "--report", r3});
  CHECK(plan.tasks[4].kind == "merge");
  CHECK(plan.tasks[4].depends_on == std::vector<std::string>{"solve-0001-0005", "solve-0006-0010", "solve-0011-0012"});
  CHECK(plan.tasks[4].argv.back() == r3);
  CHECK(plan.report == (dir / "out/report.json").string());
  // The text form: comment lines, then ID, DEPENDS, COMMAND separated by tabs.
  const std::string text = plan_to_text(plan);
  CHECK(text.find("\nprecompute\t-\t/opt/deform/bin/deform --cache ") != std::string::npos);
  CHECK(text.find("\nsolve-0006-0010\tprecompute\t") != std::string::npos);
  const json j = plan_to_json(plan);
  CHECK(j["frames"] == 12);
  CHECK(j["tasks"][1]["command"].get<std::string>().find("--frames 1-5 --skip-existing") != std::string::npos);
  o.chunk = 0;
  CHECK_THROWS_AS(plan_job(job, o), Error);
  o.chunk = 4;
  o.frames = "3-20";
  CHECK_THROWS_AS(plan_job(job, o), Error);  // frames the job does not define
  CHECK(shell_quote("it's a b") == "'it'\\''s a b'");
  CHECK(shell_quote("/a/b.json") == "/a/b.json");
}

TEST_CASE("each chunk writes its own report; merged they list every frame once") {
  const ScratchDir dir("farm-reports");
  const Job job = write_and_load(dir, cylinder_job(7));
  std::vector<std::string> reports;
  for (const char* chunk : {"1-3", "4-6", "7"}) {
    RunOptions o;
    o.frames = chunk;
    o.report = (dir / "out/report.{frames}.json").string();
    const RunSummary s = run_job(job, o);
    CHECK(s.exit_code() == kExitOk);
    reports.push_back(s.report);
  }
  CHECK(reports[0] == (dir / "out/report.0001-0003.json").string());
  CHECK(reports[2] == (dir / "out/report.0007-0007.json").string());
  // A retried chunk whose frames were all written lists them as skipped.
  RunOptions retry;
  retry.frames = "4-6";
  retry.skip_existing = true;
  retry.report = (dir / "out/retry.json").string();
  CHECK(run_job(job, retry).frames_skipped == 3);
  const json r = json::parse(read_file_bytes(retry.report));
  REQUIRE(r["frames"].size() == 3);
  CHECK(r["frames"][0]["skipped"] == true);
  reports.push_back(retry.report);
  const json m = merge_reports(reports);
  REQUIRE(m["frames"].size() == 7);
  for (int i = 0; i < 7; ++i) {
    CHECK(m["frames"][i]["frame"] == i + 1);
    CHECK_FALSE(m["frames"][i].contains("skipped"));  // the solved entry wins over the skipped one
  }
  CHECK(m["summary"]["written"] == 7);
  CHECK(m["job"] == job.file);
  CHECK(m.contains("precompute"));
  // Not a report, or a report of another job: refused.
  write_text_atomic((dir / "bad.json").string(), "{\"frames\": 3}");
  CHECK_THROWS_AS(merge_reports({reports[0], (dir / "bad.json").string()}), InputError);
  json other = json::parse(read_file_bytes(reports[1]));
  other["job"] = "/elsewhere/job.json";
  write_text_atomic((dir / "other.json").string(), other.dump());
  CHECK_THROWS_AS(merge_reports({reports[0], (dir / "other.json").string()}), InputError);
  CHECK_THROWS_AS(merge_reports({(dir / "missing.json").string()}), InputError);
}

TEST_CASE("a frame that throws anything is a failed frame; the others go on") {
  const std::vector<int> frames{1, 2, 3, 4, 5, 6};
  int done = 0;
  const auto out = solve_frames(
      frames,
      [](int f) -> json {
        switch (f) {
          case 2: throw std::bad_alloc();
          case 3: throw std::runtime_error("a library's exception");
          case 4: throw 42;
          case 5: throw InputError("pose.dmat", "no pose");
          default: return json{{"ok", f}};
        }
      },
      [&] { ++done; });
  REQUIRE(out.size() == 6);
  CHECK(done == 6);
  CHECK(out[0].error.empty());
  CHECK(out[0].report["ok"] == 1);
  CHECK(out[1].error == "out of memory");
  CHECK(out[1].code == kExitFailure);
  CHECK(out[2].error == "internal error: a library's exception");
  CHECK(out[3].error == "internal error: unknown exception");
  CHECK(out[4].code == kExitBadJob);
  CHECK(out[5].error.empty());
}

TEST_CASE("--skip-existing: a frame counts as done only if it matches its manifest entry") {
  const ScratchDir dir("farm-manifest");
  const std::string cache = (dir / "cache").string(), out = (dir / "f.obj").string();
  CHECK_FALSE(frame_output_complete(cache, out));  // missing
  write_text_atomic(out, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  CHECK_FALSE(frame_output_complete(cache, out));  // no entry: not known to be complete
  record_frame_output(cache, out);
  CHECK(frame_output_complete(cache, out));
  fs::resize_file(out, 20);  // truncated by hand
  CHECK_FALSE(frame_output_complete(cache, out));
  write_text_atomic(out, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 2\n");  // same size, other bytes
  CHECK_FALSE(frame_output_complete(cache, out));
  write_text_atomic(out, "");
  CHECK_FALSE(frame_output_complete("", out));  // 0 bytes, even without a cache
  fs::remove(out);
  fs::create_directories(out);
  CHECK_FALSE(frame_output_complete("", out));  // a folder
}

TEST_CASE("validate goes through run's checks: root, handles, components, frame token, outputs onto inputs") {
  const ScratchDir dir("farm-checks");
  auto refused_by_both = [&](const json& j, const std::string& part) {
    const Job job = write_and_load(dir, j);
    for (int which = 0; which < 2; ++which) {
      INFO((which ? "run " : "validate ") << part);
      try {
        if (which) run_job(job, {});
        else validate_job(job);
        FAIL("accepted");
      } catch (const Error& e) {
        CHECK(e.exit_code() == kExitBadJob);
        CHECK(std::string(e.what()).find(part) != std::string::npos);
      }
    }
    CHECK_FALSE(fs::exists(dir / "out/cyl.0001.obj"));
  };
  json j = cylinder_job(3);
  j["root"] = 7;
  refused_by_both(j, "/root: bone 7 does not exist");
  // Handles without bone 0: the root named has nothing to pin.
  Eigen::MatrixXd handles = read_dmat(kCyl + "/handles.dmat");
  const long nv = handles.rows();
  Eigen::MatrixXd no_zero = (handles.array() == 0).select(-1.0, handles);
  write_dmat((dir / "no-zero.dmat").string(), no_zero);
  j = cylinder_job(3);
  j["root"] = 0;
  j["handles"] = (dir / "no-zero.dmat").string();
  refused_by_both(j, "root bone 0 has no handle vertex");
  // A mesh part no handle reaches: a triangle apart from the cylinder.
  write_text_atomic((dir / "two-parts.obj").string(), read_file_bytes(kCyl + "/rest.obj") + "\nv 10 10 10\nv 11 10 10\nv 10 11 10\nf " +
                                                          std::to_string(nv + 1) + " " + std::to_string(nv + 2) + " " +
                                                          std::to_string(nv + 3) + "\n");
  Eigen::MatrixXd more(nv + 3, 1);
  more << handles, -1, -1, -1;
  write_dmat((dir / "more.dmat").string(), more);
  j = cylinder_job(3);
  j["rest"] = (dir / "two-parts.obj").string();
  j["handles"] = (dir / "more.dmat").string();
  refused_by_both(j, "connected component 1 of the mesh (3 vertices, first vertex " + std::to_string(nv) + ") holds no handle vertex");
  j = cylinder_job(3);
  j["output"]["mesh"] = "out/cyl.obj";
  refused_by_both(j, "has no frame token");
  j = cylinder_job(1);
  j["output"]["mesh"] = kCyl + "/rest.obj";
  refused_by_both(j, "is the input " + kCyl + "/rest.obj");
  j = cylinder_job(3);
  j["output"]["report"] = (dir / "job.json").string();
  refused_by_both(j, "/output/report: the output");
  j = cylinder_job(3);
  j["output"]["mesh"] = kCyl + "/../cylinder/rest.####.obj";
  CHECK_NOTHROW(validate_job(write_and_load(dir, j)));  // frames rest.0001.obj ... are not inputs
}

TEST_CASE("a job with output.gltf: chunks leave the .glb to one gltf task after them all, the same bytes as one run") {
  const ScratchDir dir("farm-gltf");
  json j = cylinder_job(7);
  j["output"]["gltf"] = "out/seq.glb";
  const Job job = write_and_load(dir, j);
  PlanOptions o;
  o.chunk = 3;
  o.executable = "/opt/deform/bin/deform";
  const FarmPlan plan = plan_job(job, o);
  const std::string glb = (dir / "out/seq.glb").string();
  std::vector<std::string> solves;
  for (const FarmTask& t : plan.tasks)
    if (t.kind == "solve") {
      solves.push_back(t.id);
      CHECK(t.argv.back() != glb);
      CHECK(std::find(t.argv.begin(), t.argv.end(), "--no-gltf") != t.argv.end());
    }
  REQUIRE(solves.size() == 3);
  const auto g = std::find_if(plan.tasks.begin(), plan.tasks.end(), [](const FarmTask& t) { return t.kind == "gltf"; });
  REQUIRE(g != plan.tasks.end());
  CHECK(g->depends_on == solves);
  CHECK(g->argv == std::vector<std::string>{o.executable, "--cache", (dir / "out/cache").string(), "export", "gltf",
                                            (dir / "job.json").string(), "-o", glb, "--frames", "1-7"});
  // The chunks as the plan runs them write no .glb; the gltf task's export then writes it.
  for (const char* chunk : {"1-3", "4-6", "7"}) {
    RunOptions r;
    r.frames = chunk;
    r.no_gltf = true;
    REQUIRE(run_job(job, r).exit_code() == kExitOk);
  }
  CHECK_FALSE(std::filesystem::exists(glb));
  StageCache cache(job.cache_dir);
  ExportRequest e;
  e.what = "gltf";
  e.path = glb;
  e.frames = "1-7";
  export_job_data(job, cache, e);
  const std::string assembled = read_file_bytes(glb);
  std::filesystem::remove_all(dir / "out");
  REQUIRE(run_job(job, RunOptions{}).exit_code() == kExitOk);
  CHECK(read_file_bytes(glb) == assembled);
}
