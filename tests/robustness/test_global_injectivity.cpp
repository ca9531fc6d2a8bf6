// Global injectivity figures of every planar method family: a frame whose image overlaps itself says
// so (`quality.overlaps`, `quality.boundary_crossings`, a warning), and the undeformed first frame
// does not. The oracle: the written mesh itself, every pair of its triangles tested for overlapping
// interiors (support/mesh_cover.hpp), which must find a pair exactly when the report says the frame
// overlaps; and a Riemann map, one-to-one by theorem.
#include "robustness/robust_harness.hpp"
#include "support/mesh_cover.hpp"
#include "support/scratch.hpp"

#include <nlohmann/json.hpp>

using namespace robust;
using nlohmann::json;
using deform_test::fresh_dir;
using deform_test::has;

namespace {

/// Whether frame `frame`'s written mesh covers some point twice, by the brute-force pair test.
bool covered_twice(const fs::path& dir, int frame) {
  Eigen::MatrixXd xy;
  Eigen::MatrixXi F;
  deform_test::read_obj_triangles(read_bytes(dir / "out" / ("m.000" + std::to_string(frame) + ".obj")), xy, F);
  REQUIRE(F.rows() > 0);
  return deform_test::covers_twice(xy, F);
}

json run_report(const fs::path& dir, const json& j, Run& r) {
  fs::remove_all(dir / "out");
  write_bytes(dir / "job.json", j.dump(1));
  r = run("run " + (dir / "job.json").string());
  check_run(r, Command::kJob, {"job.json"}, dir / "out");
  INFO(r.out);
  REQUIRE(r.code == 0);
  return json::parse(read_bytes(dir / "out" / "report.json"));
}

const json kSquare = {{100, 100}, {300, 100}, {300, 300}, {100, 300}};

json square_job(const std::string& method) {
  return {{"kind", "planar"}, {"method", method}, {"cage", {{"points", kSquare}}}, {"density", 8},
          {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
}

}  // namespace

TEST_CASE("target-cage methods: a target cage crossing itself once gives an overlapping image", "[injectivity]") {
  const fs::path dir = fresh_dir("injectivity-cage");
  // Vertex 3 pulled right of the right edge: its edge to (100, 100) crosses the right edge (x = 300)
  // once, at y = 184; the target still runs counter-clockwise (area 5500).
  const json crossed = {{100, 100}, {300, 100}, {300, 300}, {350, 205}};
  for (const std::string method : {"harmonic", "cauchy-green", "szego"}) {
    INFO(method);
    json j = square_job(method);
    j["keys"] = {{{"frame", 1}, {"cage", kSquare}}, {{"frame", 2}, {"cage", crossed}}};
    Run r;
    const json report = run_report(dir, j, r);
    const json& q1 = report["frames"][0]["quality"];
    const json& q2 = report["frames"][1]["quality"];
    CHECK(q1["overlaps"] == false);
    CHECK(q1["boundary_crossings"] == 0);
    CHECK(q2["overlaps"] == true);
    const long crossings = q2["boundary_crossings"].get<long>();
    CHECK(crossings >= 1);
    CHECK_FALSE(covered_twice(dir, 1));
    CHECK(covered_twice(dir, 2));
    CHECK(has(r.out, "job.json: frame 2: the mapped boundary crosses itself " + std::to_string(crossings) + " times"));
  }
}

TEST_CASE("control-point methods: two controls swapped give an overlapping image", "[injectivity]") {
  const fs::path dir = fresh_dir("injectivity-controls");
  const json controls = {{150, 200}, {250, 200}, {200, 130}, {200, 270}};
  const json swapped = {{250, 200}, {150, 200}, {200, 130}, {200, 270}};
  for (const std::string method : {"p2p", "mls"}) {
    INFO(method);
    json j = square_job(method);
    j["controls"] = controls;
    j["keys"] = {{{"frame", 1}, {"controls", controls}}, {{"frame", 2}, {"controls", swapped}}};
    Run r;
    const json report = run_report(dir, j, r);
    CHECK(report["frames"][0]["quality"]["overlaps"] == false);
    CHECK(report["frames"][1]["quality"]["overlaps"] == true);
    CHECK_FALSE(covered_twice(dir, 1));
    CHECK(covered_twice(dir, 2));
    CHECK(has(r.out, "job.json: frame 2: "));
    CHECK_FALSE(has(r.out, "job.json: frame 1: "));
  }
}

TEST_CASE("a Riemann map is one-to-one: no overlap", "[injectivity]") {
  const fs::path dir = fresh_dir("injectivity-riemann");
  json j = square_job("riemann");
  j["centre"] = {200, 200};
  j["keys"] = {{{"frame", 1}}};
  Run r;
  const json report = run_report(dir, j, r);
  CHECK(report["frames"][0]["quality"]["overlaps"] == false);
  CHECK(report["frames"][0]["quality"]["boundary_crossings"] == 0);
  CHECK_FALSE(covered_twice(dir, 1));
}
