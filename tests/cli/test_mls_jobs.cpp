// MLS jobs as users know them (issue 19): `"variant": "affine" | "similarity" | "rigid"`, and a job
// without a cage that warps the whole image through a regular grid. The mesh a job writes is checked
// vertex by vertex against the weighted least-squares fit of its variant solved generically
// (tests/support/mls_oracle.hpp) at the grid points; bad input is refused with exit 2 naming the field.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "support/mls_oracle.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::fresh_dir;
using deform_test::has;
using deform_test::run_deform;
using nlohmann::json;
using cd = std::complex<double>;

namespace {

const json kControls = {{60, 80}, {450, 70}, {260, 260}, {90, 430}, {420, 440}, {250, 40}};
const json kTargets = {{70, 95}, {430, 40}, {275, 250}, {120, 420}, {400, 470}, {250, 60}};

/// A whole-image MLS job on the 512 x 512 astronaut, grid every 32 px, frame 2 at the targets.
json whole_image_job(const std::string& variant) {
  json j = {{"kind", "planar"},
            {"image", deform_test::skimage_image("astronaut.png")},
            {"method", "mls"},
            {"density", 32},
            {"controls", kControls},
            {"keys", {{{"frame", 1}, {"controls", kControls}}, {{"frame", 2}, {"controls", kTargets}}}},
            {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
  if (!variant.empty()) j["variant"] = variant;
  return j;
}

std::string write_job(const fs::path& dir, const json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(1));
  return path;
}

CliResult run(const fs::path& dir, const json& j, const std::string& args = "run") {
  return run_deform("-q " + args + " '" + write_job(dir, j) + "'");
}

std::vector<cd> obj_vertices(const std::string& path) {
  std::ifstream in(path);
  std::vector<cd> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) != 0) continue;
    std::istringstream ls(line.substr(2));
    double x, y;
    ls >> x >> y;
    v.emplace_back(x, y);
  }
  return v;
}

Eigen::VectorXcd points(const json& a) {
  Eigen::VectorXcd z(static_cast<Eigen::Index>(a.size()));
  for (size_t i = 0; i < a.size(); ++i) z[static_cast<Eigen::Index>(i)] = cd(a[i][0].get<double>(), a[i][1].get<double>());
  return z;
}

/// Frame 2's mesh against the oracle at the grid points (x, y) = 32 (i, j), 17 x 17 of them.
void check_against_oracle(const fs::path& dir, const std::string& variant) {
  const std::vector<cd> v = obj_vertices((dir / "out/m.0002.obj").string());
  REQUIRE(v.size() == 17 * 17);
  const Eigen::VectorXcd p = points(kControls), q = points(kTargets);
  double worst = 0, moved = 0;
  for (int j = 0; j <= 16; ++j)
    for (int i = 0; i <= 16; ++i) {
      const cd z(32.0 * i, 32.0 * j);
      const cd at = v[static_cast<size_t>(j * 17 + i)];
      moved = std::max(moved, std::abs(at - z));
      bool control = false;
      for (Eigen::Index k = 0; k < p.size(); ++k) control = control || p[k] == z;
      if (!control) worst = std::max(worst, std::abs(at - deform_test::mls_oracle(variant, p, q, z, 1.0)));
    }
  INFO(variant);
  CHECK(moved > 5);                                            // the frame is deformed at all
  CHECK(worst < (variant == "rigid" ? 1e-5 : 1e-8) * 512);     // the oracle's own accuracy
}

}  // namespace

TEST_CASE("a whole-image MLS job without a cage maps its grid by each variant's least-squares fit") {
  for (const std::string variant : {"affine", "similarity", "rigid"}) {
    const fs::path dir = fresh_dir("mls-whole-image-" + variant);
    const CliResult r = run(dir, whole_image_job(variant));
    INFO(r.out);
    REQUIRE(r.code == 0);
    check_against_oracle(dir, variant);
    const json report = json::parse(deform::read_file_bytes((dir / "out/report.json").string()));
    CHECK(report.dump().find("whole image grid") != std::string::npos);
    CHECK(report.dump().find("control_error_max") != std::string::npos);
  }
}

TEST_CASE("the MLS variant enters the cache key: an affine job after a similarity one in the same cache is affine") {
  const fs::path dir = fresh_dir("mls-variant-cache");
  json j = whole_image_job("");  // no variant: similarity
  j["cache"] = (dir / "cache").string();
  REQUIRE(run(dir, j).code == 0);
  check_against_oracle(dir, "similarity");
  j["variant"] = "affine";
  const CliResult r = run(dir, j);
  INFO(r.out);
  REQUIRE(r.code == 0);
  check_against_oracle(dir, "affine");
  // rigid keeps a K of no columns (it maps the points itself): its entry is reused, not refused
  j["variant"] = "rigid";
  for (int pass = 0; pass < 2; ++pass) {
    const CliResult v = run_deform("-v run '" + write_job(dir, j) + "'");
    INFO(v.out);
    REQUIRE(v.code == 0);
    CHECK(has(v.out, "cache hit") == (pass == 1));
    CHECK_FALSE(has(v.out, "does not fit"));
    check_against_oracle(dir, "rigid");
  }
}

TEST_CASE("a whole-image MLS warp writes the same bytes for 1 and 2 threads, image included") {
  const fs::path dir = fresh_dir("mls-whole-image-threads");
  json j = whole_image_job("rigid");
  j["output"]["image"] = "out/w.####.exr";
  std::string bytes[2];
  for (int t = 0; t < 2; ++t) {
    const CliResult r = run(dir, j, "--threads " + std::to_string(t + 1) + " run");
    INFO(r.out);
    REQUIRE(r.code == 0);
    bytes[t] = deform::read_file_bytes((dir / "out/w.0002.exr").string()) + deform::read_file_bytes((dir / "out/m.0002.obj").string());
  }
  CHECK(bytes[0] == bytes[1]);
}

TEST_CASE("MLS refuses an unknown variant, collinear affine controls, a cageless job without an image, a grid too fine") {
  const fs::path dir = fresh_dir("mls-refusals");
  for (const char* command : {"validate", "run"}) {
    INFO(command);
    json j = whole_image_job("projective");
    CliResult r = run(dir, j, command);
    CHECK(r.code == 2);
    CHECK(has(r.out, "/variant: 'projective' is not an MLS variant: expected affine, similarity or rigid"));
    j = whole_image_job("affine");
    const json line = {{0, 0}, {100, 100}, {300, 300}};
    j["controls"] = line;
    j["keys"] = {{{"frame", 1}, {"controls", line}}};
    r = run(dir, j, command);
    CHECK(r.code == 2);
    CHECK(has(r.out, "/controls: affine MLS needs 3 control points not on one line"));
    j["variant"] = "rigid";  // two distinct controls on a line suffice for a rigid fit
    CHECK(run(dir, j, command).code == 0);
    j = whole_image_job("rigid");
    j.erase("image");
    j["output"].erase("image");
    r = run(dir, j, command);
    CHECK(r.code == 2);
    CHECK(has(r.out, "/image: a job without a \"cage\" warps its whole image"));
    j = whole_image_job("");
    j["variant"] = 3;
    CHECK(run(dir, j, command).code == 2);
    j = whole_image_job("rigid");
    j["density"] = 0.05;  // (512 / 0.05 + 1)^2 = 1.05e8 grid points
    r = run(dir, j, command);
    CHECK(r.code == 2);
    CHECK(has(r.out, "/density: a 0.05 px grid over the 512 x 512 image has about 1.05e+08 points"));
  }
}

TEST_CASE("a method that needs a cage still refuses a job without one at /cage") {
  const fs::path dir = fresh_dir("mls-cage-required");
  const json square = {{100, 100}, {300, 100}, {300, 300}, {100, 300}};
  const json p2p_controls = {{150, 150}, {250, 250}};
  for (const char* method : {"cauchy-green", "p2p"}) {
    json j = {{"kind", "planar"},
              {"image", deform_test::skimage_image("astronaut.png")},
              {"method", method},
              {"output", {{"mesh", "out/m.####.obj"}}}};
    if (std::string(method) == "p2p") {
      j["controls"] = p2p_controls;
      j["keys"] = {{{"frame", 1}, {"controls", p2p_controls}}};
    } else {
      j["keys"] = {{{"frame", 1}, {"cage", square}}};
    }
    const CliResult r = run(dir, j, "validate");
    INFO(method << ": " << r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, "/cage: required field is missing"));
  }
}

TEST_CASE("an MLS job with a cage keeps the cage's triangulation and checks its controls inside it") {
  const fs::path dir = fresh_dir("mls-with-cage");
  json j = whole_image_job("rigid");
  j["cage"] = {{"points", {{20, 20}, {490, 20}, {490, 490}, {20, 490}}}};
  j["density"] = 40;
  CliResult r = run(dir, j);
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(obj_vertices((dir / "out/m.0002.obj").string()).size() != 17 * 17);
  j["controls"][0] = {5, 5};
  j["keys"][0]["controls"][0] = {5, 5};
  r = run(dir, j, "validate");
  CHECK(r.code == 2);
  CHECK(has(r.out, "/controls/0: control point lies outside the cage"));
}

TEST_CASE("the schema takes an MLS job without a cage and refuses what the C++ validator refuses") {
  const std::string configs = std::string(DEFORM_SOURCE_DIR) + "/configs/";
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "j=json.load(open(sys.argv[2])); j.update(json.loads(sys.argv[3])); "
                         "[j.pop(k) for k in json.loads(sys.argv[4])]; jsonschema.validate(j, s)\" " +
                         configs + "schema.json " + configs + "astronaut-mls-rigid.json ";
  CHECK(std::system((py + "'{}' '[]'").c_str()) == 0);
  CHECK(std::system((py + "'{\"variant\": \"affine\"}' '[]'").c_str()) == 0);
  CHECK(std::system((py + "'{\"variant\": \"projective\"}' '[]' 2>/dev/null").c_str()) != 0);
  CHECK(std::system((py + "'{\"method\": \"p2p\"}' '[\"variant\"]' 2>/dev/null").c_str()) != 0);  // p2p needs a cage
  CHECK(std::system((py + "'{\"output\": {\"mesh\": \"m.obj\"}}' '[\"image\"]' 2>/dev/null").c_str()) != 0);
}
