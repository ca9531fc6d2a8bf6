// Chapter-4 (and planar) jobs that validate accepted but that could not finish or were no maps: a
// refinement past max_functions, a precompute past --max-memory, absurd finite values, impossible
// angle prescriptions and folded frames, and a riemann job without keys.
#include "robustness/robust_harness.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

using namespace robust;
using nlohmann::json;

namespace {

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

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

/// Write `j` as dir/job.json and run `deform ARGS dir/job.json`, checked by the product rule.
Run run_job(const fs::path& dir, const json& j, const std::string& args) {
  fs::remove_all(dir / "out");
  write_bytes(dir / "job.json", j.dump(1));
  const Run r = run(args + " " + (dir / "job.json").string());
  check_run(r, Command::kJob, {"job.json"}, dir / "out");
  return r;
}

}  // namespace

TEST_CASE("a refinement past max_functions is refused at /refine/max_functions, in validate and run") {
  const fs::path dir = fresh_dir("chapter4-max-functions");
  // 1,000 vertices: the smallest automatic candidate has s = 2 n + p = 3,000 (conformal, every vertex
  // singular) or 2,000 (harmonic, riemann's first fit), above the default 1,600. It used to be solved
  // anyway (240 s, 3.6 GB).
  for (const char* method : {"conformal", "harmonic", "riemann"})
    for (const char* command : {"validate", "run"}) {
      const Run r = run_job(dir, chapter4_job(method, polygon(1000)), command);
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
      const Run r = run_job(dir, j, std::string("--max-memory 400M ") + command);
      INFO(method << " " << command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(error_line(r.out), "/cage"));
      CHECK(has(error_line(r.out), "boundary systems"));
    }
    // the same job fits a larger budget: the refusal is the memory's
    CHECK(run_job(dir, j, "--max-memory 4G validate").code == 0);
  }
  // The finding's own case: 1,000 vertices at max_functions 3,000 ran at 3.6 GB past --max-memory 6G.
  json j = chapter4_job("conformal", polygon(1000));
  j["refine"] = {{"max_functions", 3000}};
  const Run r = run_job(dir, j, "--max-memory 6G validate");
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
  const Run bare = run_job(dir, riemann, "run");
  INFO(bare.out);
  REQUIRE(bare.code == 0);
  const std::string frame = read_bytes(dir / "out" / "m.0001.obj");
  CHECK_FALSE(frame.empty());
  CHECK_FALSE(fs::exists(dir / "out" / "m.0002.obj"));
  // the same bytes as with the dummy key it once needed
  riemann["keys"] = {{{"frame", 1}}};
  fs::remove_all(dir / "cache");
  REQUIRE(run_job(dir, riemann, "run").code == 0);
  CHECK(read_bytes(dir / "out" / "m.0001.obj") == frame);
  for (const char* method : {"cauchy-green", "szego", "p2p", "mls", "conformal", "harmonic"}) {
    json j = {{"kind", "planar"}, {"method", method}, {"cage", {{"points", cage}}}, {"density", 10},
              {"output", {{"mesh", "out/m.####.obj"}}}};
    if (std::string(method) == "p2p" || std::string(method) == "mls") j["controls"] = {{100, 100}, {120, 100}};
    if (std::string(method) == "conformal") j["singular"] = {0, 3};
    for (const char* command : {"validate", "run"}) {
      const Run r = run_job(dir, j, command);
      INFO(method << " " << command << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(error_line(r.out), "job.json: /keys: required field is missing"));
    }
  }
}
