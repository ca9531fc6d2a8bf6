// P2P job fields beyond positions: derivative handles (thesis 3.3.2) and the boundary sampling of the
// smoothness term. Oracles: the report's derivative miss of a handle against the value prescribed
// (checked against finite differences in tests/planar/test_p2p_derivatives.cpp), the written mesh of
// a job without the new fields against the same job with their defaults given, byte for byte.
#include "robustness/robust_harness.hpp"
#include "support/scratch.hpp"

#include <nlohmann/json.hpp>

using namespace robust;
using nlohmann::json;
using deform_test::fresh_dir;
using deform_test::has;

namespace {

const json kControls = {{150, 150}, {250, 150}, {200, 260}};

json p2p_job() {
  return {{"kind", "planar"}, {"method", "p2p"}, {"cage", {{"points", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}}},
          {"density", 8}, {"controls", kControls},
          {"keys", {{{"frame", 1}, {"controls", kControls}}, {{"frame", 2}, {"controls", {{140, 150}, {260, 150}, {200, 270}}}}}},
          {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
}

}  // namespace

TEST_CASE("p2p derivative handles are met closely at a small lambda, and turn the shape there", "[p2p]") {
  const fs::path dir = fresh_dir("p2p-handles");
  json j = p2p_job();
  j["lambda"] = 1e-7;
  j["derivatives"] = {{"controls", {2}}};
  j["keys"][1]["derivatives"] = {{{"rotate", 90}, {"scale", 2}}};
  const Run r = run_job_json(dir, j, "run");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const json report = json::parse(read_bytes(dir / "out" / "report.json"));
  // frame 1: the rest derivative 1 is what the identity has; frame 2: 2 e^{i 90 deg}, met closely
  CHECK(report["frames"][0]["quality"]["derivative_error_max"].get<double>() < 1e-6);
  CHECK(report["frames"][1]["quality"]["derivative_error_max"].get<double>() < 1e-3);
  CHECK(report["frames"][1]["quality"]["control_error_max"].get<double>() < 1e-2);
  // without the handle the same frame keeps g' far from 2i at the control (no figure either)
  json plain = p2p_job();
  plain["lambda"] = 1e-7;
  REQUIRE(run_job_json(dir, plain, "run").code == 0);
  CHECK_FALSE(json::parse(read_bytes(dir / "out" / "report.json"))["frames"][1]["quality"].contains("derivative_error_max"));
}

TEST_CASE("p2p: the new fields at their defaults write the same bytes as a job without them", "[p2p]") {
  const fs::path dir = fresh_dir("p2p-defaults");
  REQUIRE(run_job_json(dir, p2p_job(), "run").code == 0);
  const std::string before = read_bytes(dir / "out" / "m.0002.obj");
  json j = p2p_job();
  j["p2p"] = {{"samples_per_edge", 16}};
  REQUIRE(run_job_json(dir, j, "run").code == 0);
  CHECK(read_bytes(dir / "out" / "m.0002.obj") == before);
  // other sampling: another smoothness quadrature, another map
  j["p2p"] = {{"samples_per_edge", 40}};
  REQUIRE(run_job_json(dir, j, "run").code == 0);
  CHECK(read_bytes(dir / "out" / "m.0002.obj") != before);
}

TEST_CASE("p2p: bad derivative handles and sampling are refused naming the field", "[p2p]") {
  const fs::path dir = fresh_dir("p2p-refused");
  const auto with = [&](const json& handle) {
    json j = p2p_job();
    j["derivatives"] = {{"controls", {0}}};
    j["keys"][1]["derivatives"] = json::array({handle});  // not {handle}: a one-element brace list of a json is a copy under clang, an array under gcc
    return j;
  };
  check_refused(dir, with({{"rotate", 10}, {"scale", 0}}), "/keys/1/derivatives/0/scale");
  check_refused(dir, with({{"rotate", 10}, {"scale", -2}}), "/keys/1/derivatives/0/scale");
  check_refused(dir, with({{"rotate", 10}, {"scale", "big"}}), "/keys/1/derivatives/0/scale");
  {  // a scale that overflows to infinity in the JSON text
    json j = with({{"rotate", 10}, {"scale", 1}});
    std::string text = j.dump(1);
    const std::string one = "\"scale\": 1";
    REQUIRE(text.find(one) != std::string::npos);
    text.replace(text.find(one), one.size(), "\"scale\": 1e999");
    fs::remove_all(dir / "out");
    write_bytes(dir / "job.json", text);
    const Run r = run("validate " + (dir / "job.json").string());
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(has(error_line(r.out), "job.json"));
  }
  json j = with({{"scale", 1}});
  j["derivatives"]["controls"] = {3};
  check_refused(dir, j, "/derivatives/controls/0");
  j["derivatives"]["controls"] = {0, 0};
  check_refused(dir, j, "/derivatives/controls/1");
  j = with({{"scale", 1}});
  j["derivatives"]["weight"] = 0;
  check_refused(dir, j, "/derivatives/weight");
  // a control on the cage's edge: allowed as a position, not as a derivative handle
  j = with({{"scale", 1}});
  j["controls"][0] = {100, 150};
  j["keys"][0]["controls"][0] = {100, 150};
  j["keys"][1]["controls"][0] = {100, 150};
  check_refused(dir, j, "/derivatives/controls/0");
  j = with({{"scale", 1}});
  j["keys"][1]["derivatives"] = json::array();
  check_refused(dir, j, "/keys/1/derivatives");
  j = p2p_job();
  j["keys"][1]["derivatives"] = {{{"scale", 1}}};
  check_refused(dir, j, "/keys/1/derivatives");
  for (const json bad : {json(0), json(2000), json(2.5)}) {
    j = p2p_job();
    j["p2p"] = {{"samples_per_edge", bad}};
    check_refused(dir, j, "/p2p/samples_per_edge");
  }
}
