// Planar key interpolation through the deform executable (configs/README.md, "interpolation"):
// step keys write the earlier key's frame, smooth keys pass through the keys and leave the linear
// path between them, conformal angle keys stay unwrapped under every mode, and an unknown mode name
// is refused with exit 2 at its JSON path. The oracles are the written files themselves (a step
// frame must be byte for byte the key's frame) and closed-form rotations.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;
using nlohmann::json;

namespace {

std::string frame_file(const fs::path& dir, const std::string& stem, int frame, const std::string& ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s.%04d.%s", stem.c_str(), frame, ext.c_str());
  return (dir / name).string();
}

std::string bytes(const std::string& path) {
  REQUIRE(fs::is_regular_file(path));
  return deform::read_file_bytes(path);
}

// The horse Cauchy-Green config with three keys (1: the rest cage, 5: the config's last key, 9: half
// way back), small and quick (coarse triangulation, one sample per pixel), written to DIR/STEM.*.
std::string horse_job(const fs::path& dir, const std::string& stem, const std::string& mode) {
  const fs::path config = deform_test::kConfigsDir / "horse-cauchy-green.json";
  json j = deform_test::relocated_config(config);
  const json rest = j["keys"][0]["cage"], bent = j["keys"].back()["cage"];
  json half = rest;
  for (size_t i = 0; i < half.size(); ++i)
    for (int c = 0; c < 2; ++c) half[i][c] = 0.5 * (rest[i][c].get<double>() + bent[i][c].get<double>());
  j["keys"] = {{{"frame", 1}, {"cage", rest}}, {{"frame", 5}, {"cage", bent}}, {{"frame", 9}, {"cage", half}}};
  if (!mode.empty()) j["interpolation"] = mode;
  j["density"] = 24;
  j["supersamples"] = 1;
  return deform_test::write_config_copy(j, deform_test::read_json(config)["output"], dir, stem);
}

void run_ok(const std::string& args) {
  const CliResult r = run_deform("-q run " + args);
  INFO(r.out);
  REQUIRE(r.code == 0);
}

std::vector<std::complex<double>> obj_points(const std::string& path) {
  std::vector<std::complex<double>> v;
  std::istringstream in(bytes(path));
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    double x, y;
    if ((ls >> tag >> x >> y) && tag == "v") v.emplace_back(x, y);
  }
  return v;
}

}  // namespace

TEST_CASE("step keys: every frame of a segment is the earlier key's frame, EXR and OBJ byte for byte") {
  const ScratchDir dir("key-interpolation-step");
  run_ok(horse_job(dir, "s", "step") + " --frames 1-6");
  for (const char* ext : {"exr", "obj"}) {
    INFO(ext);
    const std::string key1 = bytes(frame_file(dir, "s", 1, ext)), key5 = bytes(frame_file(dir, "s", 5, ext));
    for (int f = 2; f <= 4; ++f) CHECK(bytes(frame_file(dir, "s", f, ext)) == key1);
    CHECK(key5 != key1);
    CHECK(bytes(frame_file(dir, "s", 6, ext)) == key5);  // the second segment steps too
  }
}

TEST_CASE("smooth keys pass through the keys and leave the linear path between them") {
  const ScratchDir dir("key-interpolation-smooth");
  run_ok(horse_job(dir, "l", "") + " --frames 1-9");
  run_ok(horse_job(dir, "c", "smooth") + " --frames 1-9");
  for (int f : {1, 5, 9}) {  // the keys: the same bytes as the linear run's
    INFO("key frame " << f);
    CHECK(bytes(frame_file(dir, "c", f, "exr")) == bytes(frame_file(dir, "l", f, "exr")));
    CHECK(bytes(frame_file(dir, "c", f, "obj")) == bytes(frame_file(dir, "l", f, "obj")));
  }
  // Between the keys the curve bends: the mapped mesh moves off the linear blend by pixels.
  for (int f : {3, 7}) {
    INFO("frame " << f);
    const auto lin = obj_points(frame_file(dir, "l", f, "obj")), smo = obj_points(frame_file(dir, "c", f, "obj"));
    REQUIRE(lin.size() == smo.size());
    double worst = 0;
    for (size_t i = 0; i < lin.size(); ++i) worst = std::max(worst, std::abs(lin[i] - smo[i]));
    CHECK(worst > 0.5);
  }
}

TEST_CASE("a key's own interpolation overrides the job's for the segment leaving it") {
  const ScratchDir dir("key-interpolation-per-key");
  run_ok(horse_job(dir, "l", "") + " --frames 3,7");
  const std::string job = horse_job(dir, "k", "");
  json j = deform_test::read_json(job);
  j["keys"][0]["interpolation"] = "step";  // 1 -> 5 steps, 5 -> 9 stays linear
  deform::write_text_atomic(job, j.dump(1));
  run_ok(job + " --frames 1,3,7");
  CHECK(bytes(frame_file(dir, "k", 3, "obj")) == bytes(frame_file(dir, "k", 1, "obj")));
  CHECK(bytes(frame_file(dir, "k", 7, "obj")) == bytes(frame_file(dir, "l", 7, "obj")));
  CHECK(bytes(frame_file(dir, "k", 3, "obj")) != bytes(frame_file(dir, "l", 3, "obj")));
}

// Thesis 4.3.3: theta is blended unwrapped. Turning every corner of a square by the same angle is a
// rotation about the anchor, so each frame's rotation is the oracle: with smooth keys of 0, 540 and
// 1080 degrees at frames 1, 4 and 13 it is the Catmull-Rom cubic of those angles (computed here),
// and it passes through three full turns; were theta reduced modulo 360, the keys would not turn.
TEST_CASE("conformal: smooth angle keys stay unwrapped and follow the cubic through 0, 540 and 1080 degrees") {
  const ScratchDir dir("key-interpolation-conformal");
  const auto turn = [](double deg) {
    json h = json::array();
    for (int v = 0; v < 4; ++v) h.push_back({{"vertex", v}, {"rotate", deg}});
    return h;
  };
  const json job = {{"kind", "planar"},
                    {"method", "conformal"},
                    {"interpolation", "smooth"},
                    {"cage", {{"points", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}}},
                    {"singular", {0, 1, 2, 3}},
                    {"anchor", {{"point", {200, 200}}}},
                    {"refine", {{"mode", "uniform"}, {"pieces", 32}}},
                    {"density", 25},
                    {"keys", {{{"frame", 1}, {"handles", json::array()}}, {{"frame", 4}, {"handles", turn(540)}},
                              {{"frame", 13}, {"handles", turn(1080)}}}},
                    {"output", {{"mesh", (dir / "sq.####.obj").string()}}}};
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, job.dump(1));
  run_ok(path);
  // Catmull-Rom on keys (1, 0), (4, 540), (13, 1080): tangents 540/3 (one-sided), 1080/12, 540/9.
  const double f0 = 1, f1 = 4, f2 = 13, v0 = 0, v1 = 540, v2 = 1080;
  const double m0 = (v1 - v0) / (f1 - f0), m1 = (v2 - v0) / (f2 - f0), m2 = (v2 - v1) / (f2 - f1);
  const auto hermite = [](double t, double a, double b, double ma, double mb, double h) {
    return (2 * t * t * t - 3 * t * t + 1) * a + (t * t * t - 2 * t * t + t) * h * ma +
           (-2 * t * t * t + 3 * t * t) * b + (t * t * t - t * t) * h * mb;
  };
  const auto source = obj_points((dir / "sq.0001.obj").string());
  REQUIRE(source.size() > 20);
  const std::complex<double> centre(200, 200);
  for (int f = 1; f <= 13; ++f) {
    const double deg = f <= 4 ? hermite((f - f0) / (f1 - f0), v0, v1, m0, m1, f1 - f0)
                              : hermite((f - f1) / (f2 - f1), v1, v2, m1, m2, f2 - f1);
    const std::complex<double> rot = std::polar(1.0, deg * M_PI / 180);
    const auto w = obj_points(frame_file(dir, "sq", f, "obj"));
    REQUIRE(w.size() == source.size());
    double worst = 0;
    for (size_t i = 0; i < w.size(); ++i) worst = std::max(worst, std::abs(w[i] - (centre + rot * (source[i] - centre))));
    INFO("frame " << f << ": " << deg << " degrees");
    CHECK(worst < 1e-3);  // pixels, on a 200 px square
  }
}

TEST_CASE("an unknown interpolation mode is refused with exit 2 at its JSON path, listing the modes") {
  const ScratchDir dir("key-interpolation-bad");
  const std::string job = horse_job(dir, "b", "cubic");
  CliResult r = run_deform("validate " + job);
  CHECK(r.code == 2);
  CHECK(has(r.out, "/interpolation"));
  CHECK(has(r.out, "'cubic'"));
  CHECK(has(r.out, "linear, step or smooth"));
  json j = deform_test::read_json(job);
  j.erase("interpolation");
  j["keys"][1]["interpolation"] = "hold";
  deform::write_text_atomic(job, j.dump(1));
  r = run_deform("run " + job);
  CHECK(r.code == 2);
  CHECK(has(r.out, "/keys/1/interpolation"));
  CHECK(has(r.out, "linear, step or smooth"));
  CHECK(!fs::exists(frame_file(dir, "b", 1, "obj")));  // nothing written
  j["keys"][1]["interpolation"] = 3;
  deform::write_text_atomic(job, j.dump(1));
  r = run_deform("validate " + job);
  CHECK(r.code == 2);
  CHECK(has(r.out, "/keys/1/interpolation"));
}
