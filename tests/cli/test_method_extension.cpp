// A new skeletal method is one unit file plus one registry line: the trivial "rest" method of
// rest_method.cpp, registered here, runs through what `deform run`, `validate` and `plan` call, and
// keeps the generic contract every registered method is held to.
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "farm/farm_plan.hpp"
#include "mesh/mesh_io.hpp"
#include "pipeline/run_job.hpp"
#include "pipeline/validate_job.hpp"
#include "skeletal_job/skeletal_methods.hpp"
#include "support/scratch.hpp"
#include "support/skeletal_contract.hpp"

namespace deform_test {
std::unique_ptr<deform::SkeletalMethod> make_rest_method(deform::SkeletalMethodFields& fields);
}

using namespace deform;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kHand = DEFORM_DATA "/skinning/hand";

json rest_job() {
  return json{{"kind", "skeletal"},
              {"rest", kHand + "/rest.obj"},
              {"skeleton", kHand + "/skeleton.tgf"},
              {"handles", kHand + "/handles.dmat"},
              {"poses", {{"dmat", kHand + "/pose.dmat"}}},
              {"method", "rest"},
              {"offset", 0.25},
              {"frames", "1-3"},
              {"output", {{"mesh", "out/hand.####.obj"}, {"report", "out/report.json"}}}};
}


}  // namespace

TEST_CASE("a skeletal method added by one unit and one registry line runs through run, validate and plan") {
  register_skeletal_method("rest", deform_test::make_rest_method);  // the registry line
  const deform_test::ScratchDir dir("method-extension");
  const std::string file = (dir / "job.json").string();
  write_text_atomic(file, rest_job().dump(2));
  const Job job = load_job(file);

  const RunSummary s = run_job(job, RunOptions{});
  CHECK(s.exit_code() == kExitOk);
  CHECK(s.frames_written == 3);
  const TriMesh rest = read_mesh(kHand + "/rest.obj");
  for (const char* frame : {"out/hand.0001.obj", "out/hand.0003.obj"}) {
    const TriMesh m = read_mesh((dir / frame).string());
    REQUIRE(m.V.rows() == rest.V.rows());
    CHECK((m.V.array() - rest.V.array() - 0.25).abs().maxCoeff() < 1e-6);  // OBJ keeps 9 digits
  }
  CHECK(json::parse(read_file_bytes((dir / "out/report.json").string()))["precompute"]["rest_offset"] == 0.25);

  const json v = validate_job(job);
  CHECK(v["frames"] == 3);
  CHECK(v["conditioning"]["system"].get<std::string>().find("influence fields") != std::string::npos);

  PlanOptions po;
  po.chunk = 2;
  po.executable = "deform";
  const FarmPlan plan = plan_job(job, po);
  REQUIRE(plan.tasks.size() == 4);  // precompute, two solve chunks, the report merge: no anchors stage
  CHECK(plan.tasks[0].kind == "precompute");
  CHECK(plan.tasks[1].kind == "solve");
  CHECK(plan.tasks[1].depends_on == std::vector<std::string>{"precompute"});
  CHECK(plan.tasks[3].kind == "merge");

  // The generic contract of every registered method, on the method at offset 0 (the identity pose
  // must then return the rest mesh).
  json at_rest = rest_job();
  at_rest.erase("offset");
  deform_test::check_skeletal_contract(at_rest, file, (dir / "contract-cache").string());

  CHECK_THROWS_AS(register_skeletal_method("rest", deform_test::make_rest_method), InternalError);
}
