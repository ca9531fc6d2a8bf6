#include <algorithm>
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include <nlohmann/json.hpp>

#include "job/job.hpp"
#include "job_parse_errors.hpp"

using namespace deform;
using nlohmann::json;
using deform_test::contains;

namespace {
const std::string kData = DEFORM_DATA "/skinning/context-aware";

json skeletal_job() {
  return json{{"kind", "skeletal"},
              {"rest", "rest.obj"},
              {"skeleton", "skeleton.tgf"},
              {"handles", "handles.dmat"},
              {"poses", {{"dmat", "pose.dmat"}}},
              {"method", "poisson"},
              {"output", {{"mesh", "out/human.####.obj"}, {"report", "out/report.json"}}}};
}
json planar_job() {
  return json{{"kind", "planar"},
              {"cage", {{"points", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}}},
              {"method", "cauchy-green"},
              {"keys", {{{"frame", 1}, {"cage", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}},
                        {{"frame", 10}, {"cage", {{0, 0}, {120, 0}, {100, 100}, {0, 100}}}}}},
              {"output", {{"mesh", "out/p.####.obj"}}}};
}

// The message of parsing `j` (exit 2 checked); empty if it parsed.
std::string error_of(const json& j) { return deform_test::parse_error_of(j, kData); }
}  // namespace

TEST_CASE("a valid skeletal job parses into typed fields with resolved paths") {
  const Job job = parse_job(skeletal_job().dump(), "job.json", kData);
  CHECK(job.kind == "skeletal");
  CHECK(job.skeletal.rest == kData + "/rest.obj");
  CHECK(job.skeletal.pose_dmat == kData + "/pose.dmat");
  CHECK(job.skeletal.method == "poisson");
  CHECK(job.skeletal.pin == "translation");
  CHECK(job.skeletal.cutoff == 0.95);
  CHECK(job.output.mesh == kData + "/out/human.####.obj");
  CHECK(job.cache_dir == kData + "/out/cache");
  // The method's own fields are its unit's (tests/skeletal_job): the job keeps the object for it.
  REQUIRE(job.skeletal.json);
  const auto& common = job.skeletal.common_fields;
  for (const char* f : {"kind", "rest", "skeleton", "handles", "poses", "method", "output"})
    CHECK(std::find(common.begin(), common.end(), f) != common.end());
}

// The method's own fields and key contents are the method unit's (tests/planar_job).
TEST_CASE("a valid planar job parses the common fields and keeps the job object for its method") {
  const Job job = parse_job(planar_job().dump(), "job.json", kData);
  REQUIRE(job.planar.keys.size() == 2);
  CHECK(job.planar.keys[1].frame == 10);
  CHECK(job.planar.keys[1].json_path == "/keys/1");
  CHECK(job.planar.cage.size() == 4);
  CHECK(job.planar.cage[1] == std::complex<double>(100, 0));
  CHECK(job.planar.method == "cauchy-green");
  REQUIRE(job.planar.json);
  CHECK((*job.planar.json)["keys"][1]["cage"][1][0] == 120);
  const auto& common = job.planar.common_fields;
  for (const char* f : {"kind", "cage", "method", "keys", "output", "density"})
    CHECK(std::find(common.begin(), common.end(), f) != common.end());
}

// Whether a method needs keys is its unit's to say (require_keys, tests/robustness/test_chapter4_limits.cpp).
TEST_CASE("a planar job without keys is one frame, frame 1; an empty list of keys is refused") {
  json j = planar_job();
  j.erase("keys");
  const Job job = parse_job(j.dump(), "job.json", kData);
  REQUIRE(job.planar.keys.size() == 1);
  CHECK(job.planar.keys[0].frame == 1);
  CHECK(job.planar.keys[0].json_path == "/keys");
  j["keys"] = json::array();
  CHECK(error_of(j).find("/keys: expected at least one key") != std::string::npos);
}

TEST_CASE("each kind of job mistake names the file, the JSON path and what was expected") {
  SECTION("malformed JSON") {
    std::string msg;
    try {
      parse_job("{\"kind\": \"planar\",", "job.json", kData);
    } catch (const JobError& e) {
      msg = e.what();
    }
    CHECK(contains(msg, "job.json: malformed JSON"));
  }
  SECTION("unknown nested field") {
    json j = skeletal_job();
    j["output"]["mesh_pattern"] = "x.obj";
    CHECK(contains(error_of(j), "/output/mesh_pattern: unknown field"));
  }
  SECTION("missing required field") {
    json j = skeletal_job();
    j.erase("rest");
    CHECK(contains(error_of(j), "job.json: /rest: required field is missing"));
  }
  SECTION("wrong type") {
    json j = skeletal_job();
    j["cutoff"] = "high";
    CHECK(contains(error_of(j), "/cutoff: expected a number, found string"));
  }
  SECTION("value out of range") {
    json j = skeletal_job();
    j["cutoff"] = 1.5;
    CHECK(contains(error_of(j), "/cutoff: expected a cut-off in (0, 1]"));
  }
  SECTION("not one of the choices") {
    json j = skeletal_job();
    j["pin"] = "centroid";
    CHECK(contains(error_of(j), "/pin: 'centroid' is not one of: translation, root-handle"));
  }
  SECTION("missing input file") {
    json j = skeletal_job();
    j["handles"] = "nothere.dmat";
    CHECK(contains(error_of(j), "/handles: file not found: " + kData + "/nothere.dmat"));
  }
  SECTION("bad frame spec") {
    json j = skeletal_job();
    j["frames"] = "10-1";
    CHECK(contains(error_of(j), "/frames: frame spec '10-1'"));
  }
  SECTION("bad output extension") {
    json j = skeletal_job();
    j["output"]["mesh"] = "out/a.####.stl";
    CHECK(contains(error_of(j), "/output/mesh: expected a file ending in .obj or .ply"));
  }
  SECTION("a cage point of the wrong length") {
    json j = planar_job();
    j["cage"]["points"][2] = {100, 100, 3};
    CHECK(contains(error_of(j), "/cage/points/2: expected 2 numbers, found 3"));
  }
  SECTION("key frames out of order") {
    json j = planar_job();
    j["keys"][1]["frame"] = 1;
    CHECK(contains(error_of(j), "/keys/1/frame: key frames must increase"));
  }
  SECTION("a selector with both shapes") {
    json j = skeletal_job();
    j["handles"] = json::array({{{"bone", 0}, {"sphere", {{"center", {0, 0, 0}}, {"radius", 1}}}, {"box", {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}}}}});
    CHECK(contains(error_of(j), "/handles/0: give exactly one of \"sphere\" or \"box\""));
  }
  SECTION("a pose key bone that is not an index") {
    json j = skeletal_job();
    j["poses"] = {{"keys", {{{"frame", 1}, {"bones", {{"elbow", {0, 0, 90}}}}}}}};
    CHECK(contains(error_of(j), "/poses/keys/0/bones/elbow: bone keys are 0-based bone indices"));
  }
  SECTION("a wrong kind") {
    json j = skeletal_job();
    j["kind"] = "volumetric";
    CHECK(contains(error_of(j), "/kind: 'volumetric' is not one of: skeletal, planar"));
  }
}

TEST_CASE("rotation-vector keys accept bones by index and full rotation lists") {
  json j = skeletal_job();
  j["poses"] = {{"keys", {{{"frame", 1}, {"bones", {{"1", {0, 0, 0}}}}}, {{"frame", 48}, {"rotations", {{0, 0, 0}, {0, 0, 360}}}}}}};
  const Job job = parse_job(j.dump(), "job.json", kData);
  REQUIRE(job.skeletal.keys.size() == 2);
  CHECK(job.skeletal.keys[0].bones == std::vector<int>{1});
  CHECK(job.skeletal.keys[1].bones == std::vector<int>{0, 1});
  CHECK(job.skeletal.keys[1].rotations[1].z() == 360.0);
}

TEST_CASE("a missing generated input names the command that makes it (inputs_from)") {
  json j = skeletal_job();
  j["rest"] = "../../out/data/never-made.off";
  const std::string plain = error_of(j);
  CHECK_THAT(plain, Catch::Contains("/rest: file not found:") && Catch::Contains("never-made.off"));
  CHECK_THAT(plain, !Catch::Contains("made by"));
  j["inputs_from"] = "bash data-gen/debian_data.sh";
  CHECK_THAT(error_of(j), Catch::Contains("never-made.off (this job's generated inputs are made by: bash "
                                          "data-gen/debian_data.sh)"));
  j["inputs_from"] = json::array({"x"});
  CHECK_THAT(error_of(j), Catch::Contains("/inputs_from"));
}

TEST_CASE("skeletal keys take translations, scales and interpolation modes; bad ones are refused by path") {
  json j = skeletal_job();
  j["poses"] = {{"keys",
                 {{{"frame", 1}, {"rotations", {{0, 0, 0}, {0, 0, 0}}}, {"translations", {{1, 2, 3}}}, {"scales", {2, {1, 0.5, 3}}},
                   {"interpolation", "step"}},
                  {{"frame", 5}, {"bones", {{"1", {0, 0, 90}}}}, {"translations", {{"0", {0, 0, 1}}}}, {"scales", {{"1", 1.5}}}}}}};
  j["interpolation"] = "smooth";
  const Job job = parse_job(j.dump(), "job.json", kData);
  CHECK(job.skeletal.interpolation == KeyInterpolation::kSmooth);
  const auto& k = job.skeletal.keys;
  REQUIRE(k.size() == 2);
  CHECK(k[0].has_interpolation);
  CHECK(k[0].interpolation == KeyInterpolation::kStep);
  CHECK_FALSE(k[1].has_interpolation);
  CHECK(k[0].translation_bones == std::vector<int>{0});
  CHECK(k[0].translations[0] == Eigen::Vector3d(1, 2, 3));
  CHECK(k[0].scale_bones == std::vector<int>{0, 1});
  CHECK(k[0].scales[0] == Eigen::Vector3d(2, 2, 2));
  CHECK(k[0].scales[1] == Eigen::Vector3d(1, 0.5, 3));
  CHECK(k[1].translation_bones == std::vector<int>{0});
  CHECK(k[1].scale_bones == std::vector<int>{1});
  CHECK(k[1].scales[0] == Eigen::Vector3d(1.5, 1.5, 1.5));
  const auto common = job.skeletal.common_fields;
  CHECK(std::find(common.begin(), common.end(), "interpolation") != common.end());

  json bad = j;
  bad["poses"]["keys"][1]["scales"] = {{"1", 0}};
  CHECK(contains(error_of(bad), "/poses/keys/1/scales/1"));
  CHECK(contains(error_of(bad), "positive finite scale"));
  bad["poses"]["keys"][1]["scales"] = json::array({1, {1, -2, 1}});
  CHECK(contains(error_of(bad), "/poses/keys/1/scales/1"));
  bad = j;
  bad["poses"]["keys"][0]["scales"] = {1e308 * 10};  // JSON has no infinity: the parser's own limit
  CHECK_FALSE(error_of(bad).empty());
  bad = j;
  bad["poses"]["keys"][0]["translations"] = {{1, 2}};
  CHECK(contains(error_of(bad), "/poses/keys/0/translations/0"));
  bad = j;
  bad["poses"]["keys"][0]["interpolation"] = "cubic";
  CHECK(contains(error_of(bad), "/poses/keys/0/interpolation"));
  CHECK(contains(error_of(bad), "linear, step or smooth"));
  bad = j;
  bad["interpolation"] = "bezier";
  CHECK(contains(error_of(bad), "/interpolation"));
  bad = skeletal_job();
  bad["interpolation"] = "step";
  CHECK(contains(error_of(bad), "DMAT poses"));
  bad = j;
  bad["poses"]["keys"][1]["translations"] = {{"x", {0, 0, 1}}};
  CHECK(contains(error_of(bad), "0-based bone indices"));
}

TEST_CASE("output.gltf, output.normals and fps: defaults, values, refusals naming the path") {
  const Job plain = parse_job(skeletal_job().dump(), "job.json", kData);
  CHECK(plain.output.gltf.empty());
  CHECK(plain.output.normals);
  CHECK(plain.fps == 24.0);
  json j = skeletal_job();
  j["output"]["gltf"] = "out/seq.glb";
  j["output"]["normals"] = false;
  j["fps"] = 30;
  const Job job = parse_job(j.dump(), "job.json", kData);
  CHECK(job.output.gltf == kData + "/out/seq.glb");
  CHECK(!job.output.normals);
  CHECK(job.fps == 30.0);
  const auto refused = [&](json bad, const std::string& path) {
    try {
      parse_job(bad.dump(), "job.json", kData);
      FAIL("accepted: " << bad.dump());
    } catch (const JobError& e) {
      CHECK(e.json_path() == path);
    }
  };
  json bad = j;
  bad["output"]["gltf"] = "out/seq.gltf";
  refused(bad, "/output/gltf");
  bad = j;
  bad["output"].erase("mesh");
  bad["output"]["image"] = "out/x.####.exr";
  bad["kind"] = "planar";
  refused(bad, "/output/gltf");
  for (const json fps : {json(0), json(-1), json(1e9), json("24")}) {
    bad = j;
    bad["fps"] = fps;
    refused(bad, "/fps");
  }
  bad = j;
  bad["output"]["normals"] = "yes";
  refused(bad, "/output/normals");
}
