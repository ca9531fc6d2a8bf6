// The context method's own fields (skeletal_job/context_examples.hpp): examples and the anchor budget
// are read by its unit, with the JSON path of a bad one.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "job/job.hpp"
#include "skeletal_job/context_examples.hpp"

using namespace deform;
using nlohmann::json;

namespace {

const std::string kData = DEFORM_DATA "/skinning/context-aware";

json context_job() {
  return json{{"kind", "skeletal"},
              {"rest", "rest.obj"},
              {"skeleton", "skeleton.tgf"},
              {"handles", "handles.dmat"},
              {"poses", {{"dmat", "pose.dmat"}}},
              {"method", "context"},
              {"examples", json::array({{{"mesh", "eg0.obj"}, {"pose", "eg0.dmat"}}})},
              {"output", {{"mesh", "out/human.####.obj"}}}};
}

ContextSpec spec_of(const json& j) {
  const Job job = parse_job(j.dump(), "job.json", kData);
  JsonObject top(JsonValue(*job.skeletal.json, job.file, ""));
  return read_context_spec(top, job);
}

std::string error_of(const json& j) {
  try {
    spec_of(j);
  } catch (const JobError& e) {
    CHECK(e.exit_code() == kExitBadJob);
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("context examples: paths resolved against the job, inline poses in degrees, none refused") {
  ContextSpec s = spec_of(context_job());
  REQUIRE(s.examples.size() == 1);
  CHECK(s.examples[0].mesh == kData + "/eg0.obj");
  CHECK(s.examples[0].pose == kData + "/eg0.dmat");
  CHECK(s.file == "job.json");
  json j = context_job();
  j["examples"][0]["pose"] = json::array({{0, 0, 90}, {0, 0, 0}});
  s = spec_of(j);
  CHECK(s.examples[0].pose.empty());
  CHECK(s.examples[0].rotations(0, 2) == 90.0);
  j["examples"] = json::array();
  CHECK_THAT(error_of(j), Catch::Contains("job.json: /examples: expected at least one example"));
  j.erase("examples");
  CHECK_THAT(error_of(j), Catch::Contains("job.json: /method: the context method needs \"examples\""));
  j = context_job();
  j["examples"][0]["mesh"] = "nothere.obj";
  CHECK_THAT(error_of(j), Catch::Contains("/examples/0/mesh: file not found"));
}

TEST_CASE("anchors.tolerance: kept with a budget, alone it lifts the budget to every face; outside (0, 1) refused") {
  json j = context_job();
  j["anchors"] = {{"count", 50}, {"tolerance", 0.2}};
  ContextSpec s = spec_of(j);
  CHECK(s.anchor_count == 50);
  CHECK(s.anchor_tolerance == 0.2);
  CHECK(anchor_budget(s, 1000) == 50);
  j["anchors"] = {{"tolerance", 0.2}};
  s = spec_of(j);
  CHECK(s.anchor_count == 0);
  CHECK(s.anchor_fraction == 1.0);
  CHECK(anchor_budget(s, 1000) == 1000);
  for (double bad : {0.0, 1.0, -0.1}) {
    j["anchors"] = {{"fraction", 0.02}, {"tolerance", bad}};
    CHECK_THAT(error_of(j), Catch::Contains("/anchors/tolerance"));
  }
  j["anchors"] = {{"fraction", 0.02}, {"count", 3}};
  CHECK_THAT(error_of(j), Catch::Contains("/anchors: give \"fraction\" or \"count\", not both"));
}

TEST_CASE("the anchor budget: a fraction of the faces rounded, at least one, at most every face") {
  ContextSpec s;
  s.anchor_fraction = 0.02;
  CHECK(anchor_budget(s, 1000) == 20);
  CHECK(anchor_budget(s, 10) == 1);
  s.anchor_count = 5000;
  CHECK(anchor_budget(s, 1000) == 1000);
}
