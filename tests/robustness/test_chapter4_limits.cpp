// Chapter-4 (and planar) jobs that validate accepted but that could not finish or were no maps: a
// refinement past max_functions, a precompute past --max-memory, absurd finite values, impossible
// angle prescriptions and folded frames, and a riemann job without keys.
#include "robustness/robust_harness.hpp"
#include "support/mesh_cover.hpp"
#include "support/scratch.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

using namespace robust;
using nlohmann::json;
using deform_test::fresh_dir;
using deform_test::has;

namespace {

/// A regular n-gon of radius 400 about (500, 500).
json polygon(int n) {
  json pts = json::array();
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979 * i / n;
    pts.push_back({500 + 400 * std::cos(a), 500 + 400 * std::sin(a)});
  }
  return pts;
}

/// A chapter-4 job on `cage`: conformal and harmonic keyed by the cage itself (every vertex of a
/// conformal target cage is singular), riemann about the centre.
json chapter4_job(const std::string& method, const json& cage) {
  json j = {{"kind", "planar"}, {"method", method}, {"cage", {{"points", cage}}}, {"density", 40},
            {"output", {{"mesh", "out/m.####.obj"}}}};
  if (method == "riemann") {
    j["centre"] = {500, 500};
    j["keys"] = {{{"frame", 1}}};
  } else {
    j["keys"] = {{{"frame", 1}, {"cage", cage}}};
  }
  return j;
}

}  // namespace

TEST_CASE("a refinement past max_functions is refused at /refine/max_functions, in validate and run") {
  const fs::path dir = fresh_dir("chapter4-max-functions");
  // 1,000 vertices: the smallest automatic candidate has s = 2 n + p = 3,000 (conformal, every vertex
  // singular) or 2,000 (harmonic, riemann's first fit), above the default 1,600. It used to be solved
  // anyway (240 s, 3.6 GB).
  for (const char* method : {"conformal", "harmonic", "riemann"})
    for (const char* command : {"validate", "run"}) {
      const Run r = run_job_json(dir, chapter4_job(method, polygon(1000)), command);
      INFO(method << " " << command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(error_line(r.out), "/refine/max_functions"));
    }
}

TEST_CASE("a chapter-4 precompute past --max-memory is refused at /cage before it starts") {
  const fs::path dir = fresh_dir("chapter4-memory");
  // 400 vertices on 400 uniform pieces: k = 3,200 samples by s = 800..1,200 functions, about 0.3-0.6
  // GB of boundary systems (measured peak 0.2-0.5 GB above the executable's own), with little else.
  for (const char* method : {"conformal", "harmonic", "riemann"}) {
    json j = chapter4_job(method, polygon(400));
    j["refine"] = {{"mode", "uniform"}, {"pieces", 400}};
    for (const char* command : {"validate", "run"}) {
      const Run r = run_job_json(dir, j, std::string("--max-memory 400M ") + command);
      INFO(method << " " << command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(error_line(r.out), "/cage"));
      CHECK(has(error_line(r.out), "boundary systems"));
    }
    // the same job fits a larger budget: the refusal is the memory's
    CHECK(run_job_json(dir, j, "--max-memory 4G validate").code == 0);
  }
  // The finding's own case: 1,000 vertices at max_functions 3,000 ran at 3.6 GB past --max-memory 6G.
  json j = chapter4_job("conformal", polygon(1000));
  j["refine"] = {{"max_functions", 3000}};
  const Run r = run_job_json(dir, j, "--max-memory 6G validate");
  INFO(r.out);
  CHECK(r.code == 2);
  CHECK(has(error_line(r.out), "/cage"));
}

TEST_CASE("a riemann job without keys is one frame; a method whose map needs keys refuses their absence at /keys") {
  const fs::path dir = fresh_dir("chapter4-no-keys");
  json cage = json::array();
  for (int i = 0; i < 12; ++i) {
    const double a = 2 * 3.14159265358979 * i / 12;
    cage.push_back({100 + 60 * std::cos(a), 100 + 60 * std::sin(a)});
  }
  json riemann = {{"kind", "planar"}, {"method", "riemann"}, {"cage", {{"points", cage}}}, {"centre", {100, 100}},
                  {"refine", {{"mode", "uniform"}, {"pieces", 48}}}, {"density", 10},
                  {"output", {{"mesh", "out/m.####.obj"}}}};
  const Run bare = run_job_json(dir, riemann, "run");
  INFO(bare.out);
  REQUIRE(bare.code == 0);
  const std::string frame = read_bytes(dir / "out" / "m.0001.obj");
  CHECK_FALSE(frame.empty());
  CHECK_FALSE(fs::exists(dir / "out" / "m.0002.obj"));
  // the same bytes as with the dummy key it once needed
  riemann["keys"] = {{{"frame", 1}}};
  fs::remove_all(dir / "cache");
  REQUIRE(run_job_json(dir, riemann, "run").code == 0);
  CHECK(read_bytes(dir / "out" / "m.0001.obj") == frame);
  for (const char* method : {"cauchy-green", "szego", "p2p", "mls", "conformal", "harmonic"}) {
    json j = {{"kind", "planar"}, {"method", method}, {"cage", {{"points", cage}}}, {"density", 10},
              {"output", {{"mesh", "out/m.####.obj"}}}};
    if (std::string(method) == "p2p" || std::string(method) == "mls") j["controls"] = {{100, 100}, {120, 100}};
    if (std::string(method) == "conformal") j["singular"] = {0, 3};
    for (const char* command : {"validate", "run"}) {
      const Run r = run_job_json(dir, j, command);
      INFO(method << " " << command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(error_line(r.out), "job.json: /keys: required field is missing"));
    }
  }
}

namespace {

/// A square with rotational handles at its four corners, placed by an anchor (configs/square-handles-conformal.json).
json square_handles(const json& handles) {
  return {{"kind", "planar"},
          {"method", "conformal"},
          {"cage", {{"points", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}}},
          {"singular", {0, 1, 2, 3}},
          {"anchor", {{"point", {200, 200}}}},
          {"refine", {{"mode", "uniform"}, {"pieces", 64}}},
          {"density", 20},
          {"keys", {{{"frame", 1}, {"handles", json::array()}}, {{"frame", 3}, {"handles", handles}}}},
          {"output", {{"mesh", "out/m.####.obj"}}}};
}

}  // namespace

TEST_CASE("impossible chapter-4 prescriptions are refused naming the key: corners past 0 or 360 degrees, a mirrored target, a Riemann centre on the boundary") {
  const fs::path dir = fresh_dir("chapter4-impossible");
  auto refused_at = [&](const json& j, const std::string& path) {
    for (const char* command : {"validate", "run"}) {
      const Run r = run_job_json(dir, j, command);
      INFO(command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(error_line(r.out), "job.json: " + path + ":"));
    }
  };
  // The square's corners are 90 degrees: opened by -100 they would be -10, by 280 they would be 370.
  refused_at(square_handles({{{"vertex", 3}, {"open", -100}}}), "/keys/1/handles/0/open");
  refused_at(square_handles({{{"vertex", 1}, {"rotate", 10}}, {{"vertex", 2}, {"open", 280}}}), "/keys/1/handles/1/open");
  // within (0, 360]: a map
  CHECK(run_job_json(dir, square_handles({{{"vertex", 3}, {"open", -80}}, {{"vertex", 2}, {"open", 260}}}), "validate").code == 0);

  // A target cage that is the cage mirrored (x -> 400 - x, the same vertex order): clockwise.
  json mirrored = square_handles(json::array());
  mirrored.erase("singular");
  mirrored.erase("anchor");
  mirrored["keys"] = {{{"frame", 1}, {"cage", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}},
                      {{"frame", 3}, {"cage", {{300, 100}, {100, 100}, {100, 300}, {300, 300}}}}};
  refused_at(mirrored, "/keys/1/cage");

  // A Riemann centre 1e-6 px from the bottom edge of a 100 px square.
  json riemann = {{"kind", "planar"}, {"method", "riemann"}, {"cage", {{"points", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}}},
                  {"centre", {50, 1e-6}}, {"density", 10}, {"keys", {{{"frame", 1}}}}, {"output", {{"mesh", "out/m.####.obj"}}}};
  refused_at(riemann, "/centre");
  riemann["centre"] = {50, 50};
  CHECK(run_job_json(dir, riemann, "validate").code == 0);
}

TEST_CASE("a written frame that folds is warned on stderr with the frame and the count") {
  const fs::path dir = fresh_dir("chapter4-folds");
  // The Riemann centre 1.5 px from the edge of a 100 px square: beyond the finest pieces (1.1 px), but
  // the map still folds a few dozen triangles there.
  json riemann = {{"kind", "planar"}, {"method", "riemann"}, {"cage", {{"points", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}}},
                  {"centre", {50, 1.5}}, {"density", 4}, {"keys", {{{"frame", 1}}}}, {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
  const Run r = run_job_json(dir, riemann, "run");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const json report = json::parse(read_bytes(dir / "out" / "report.json"));
  const long folds = report["frames"][0]["quality"]["folds"].get<long>();
  REQUIRE(folds > 0);
  CHECK(has(r.out, "warning: "));
  CHECK(has(r.out, "job.json: frame 1: " + std::to_string(folds) + " of "));
  CHECK(has(r.out, "triangles fold"));
  // and a frame without folds says nothing of folds
  riemann["centre"] = {50, 50};
  riemann["refine"] = {{"mode", "uniform"}, {"pieces", 64}};
  const Run clean = run_job_json(dir, riemann, "run");
  REQUIRE(clean.code == 0);
  CHECK(json::parse(read_bytes(dir / "out" / "report.json"))["frames"][0]["quality"]["folds"] == 0);
  CHECK_FALSE(has(clean.out, "fold"));
}

TEST_CASE("a handle turned by 1080 degrees: the mapped boundary crosses itself, counted in the report and warned") {
  const fs::path dir = fresh_dir("chapter4-crossings");
  // The square of configs/square-handles-conformal.json with one corner turned three full turns: the
  // image of the boundary winds over itself, whatever the derivative does.
  json j = {{"kind", "planar"}, {"method", "conformal"}, {"cage", {{"points", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}}},
            {"singular", {0, 1, 2, 3}}, {"anchor", {{"point", {200, 200}}, {"target", {200, 200}}, {"scale", 1}}},
            {"refine", {{"mode", "uniform"}, {"pieces", 64}}}, {"density", 10},
            {"keys", {{{"frame", 1}, {"handles", json::array()}}, {{"frame", 2}, {"handles", {{{"vertex", 1}, {"rotate", 1080}}}}}}},
            {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
  const Run r = run_job_json(dir, j, "run");
  INFO(r.out);
  REQUIRE(r.code == 0);
  const json report = json::parse(read_bytes(dir / "out" / "report.json"));
  CHECK(report["frames"][0]["quality"]["boundary_crossings"] == 0);  // frame 1: the square itself
  CHECK(report["frames"][0]["quality"]["overlaps"] == false);
  const long crossings = report["frames"][1]["quality"]["boundary_crossings"].get<long>();
  CHECK(crossings > 0);
  CHECK(report["frames"][1]["quality"]["overlaps"] == true);
  // the written mesh covers points twice (every pair of triangles tested, support/mesh_cover.hpp)
  Eigen::MatrixXd xy;
  Eigen::MatrixXi F;
  deform_test::read_obj_triangles(read_bytes(dir / "out" / "m.0002.obj"), xy, F);
  CHECK(deform_test::covers_twice(xy, F));
  CHECK(has(r.out, "job.json: frame 2: the mapped boundary crosses itself " + std::to_string(crossings) + " times"));
  CHECK_FALSE(has(r.out, "frame 1: the mapped boundary"));
}

TEST_CASE("absurd finite values: a cage at 1e150 px, a density of 1e-300, a conformal target at 1e200") {
  const fs::path dir = fresh_dir("chapter4-absurd");
  json j = square_handles({{{"vertex", 3}, {"open", 20}}});
  // 1e300 points: refused at /density with a count that is a number (it printed -9223372036854775808)
  j["density"] = 1e-300;
  for (const double s : {1.0, 1e150}) {
    json k = j;
    if (s > 1) {
      k["density"] = 10;
      for (auto& p : k["cage"]["points"]) p = {p[0].get<double>() * s, p[1].get<double>() * s};
      k["anchor"] = {{"point", {2e152, 2e152}}};
    }
    const Run r = run_job_json(dir, k, "validate");
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(has(error_line(r.out), "job.json: /density:"));
    CHECK_FALSE(has(r.out, "-9223372036854775808"));
  }
  // A target cage at 1e200 px, the cage's orientation: its area overflows, yet it is no mirror image.
  json far = square_handles(json::array());
  far.erase("singular");
  far.erase("anchor");
  far["keys"] = {{{"frame", 1}, {"cage", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}},
                 {{"frame", 3}, {"cage", {{1e200, 1e200}, {3e200, 1e200}, {3e200, 3e200}, {1e200, 3e200}}}}};
  const Run r = run_job_json(dir, far, "validate");
  INFO(r.out);
  CHECK(r.code == 0);
}
