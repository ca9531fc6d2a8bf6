// Pipeline-level checks of the chapter-4 planar methods (conformal, harmonic, riemann) through the
// deform executable: the reports' figures, the written frames, and the refusals of bad input.
#include <catch2/catch.hpp>

#include <array>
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

std::string write(const fs::path& dir, const json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(1));
  return path;
}

fs::path config_file(const std::string& name) { return deform_test::kConfigsDir / (name + ".json"); }

// The config `name`, movable into a test's folder (its inputs absolute, no outputs).
json config(const std::string& name) { return deform_test::relocated_config(config_file(name)); }

// A job (config `name` as changed by the test) run into `dir` as f.####.obj and f.json; its report.
json run_changed(const std::string& name, const json& j, const fs::path& dir) {
  const std::string job = deform_test::write_config_copy(j, deform_test::read_json(config_file(name))["output"], dir, "f", false);
  const CliResult r = run_deform("-q run " + job);
  INFO(r.out);
  REQUIRE(r.code == 0);
  return deform_test::read_json(dir / "f.json");
}

// The config `name` run into `dir` (meshes f.####.obj and report f.json); its report.
json run_config(const std::string& name, const fs::path& dir, const std::string& method = "") {
  json j = config(name);
  if (!method.empty()) {  // the same job by another method (its own fields dropped)
    j["method"] = method;
    j.erase("refine");
  }
  return run_changed(name, j, dir);
}

// The first two numbers of every `tag` line of an OBJ deform wrote, as x + i y.
std::vector<std::complex<double>> obj_pairs(const std::string& path, const std::string& want) {
  std::vector<std::complex<double>> v;
  std::istringstream in(deform::read_file_bytes(path));
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    double x, y;
    if ((ls >> tag >> x >> y) && tag == want) v.emplace_back(x, y);
  }
  return v;
}

// The vertices of an OBJ, in pixels (planar frames lie at z = 0).
std::vector<std::complex<double>> obj_points(const std::string& path) { return obj_pairs(path, "v"); }

json square_handles_job(const fs::path& dir) {
  return {{"kind", "planar"},
          {"method", "conformal"},
          {"cage", {{"points", {{100, 100}, {300, 100}, {300, 300}, {100, 300}}}}},
          {"singular", {0, 1, 2, 3}},
          {"anchor", {{"point", {200, 200}}}},
          {"refine", {{"mode", "uniform"}, {"pieces", 32}}},
          {"density", 25},
          {"keys", {{{"frame", 1}, {"handles", json::array()}},
                    {{"frame", 13}, {"handles", {{{"vertex", 0}, {"rotate", 1080}}, {{"vertex", 1}, {"rotate", 1080}},
                                                 {{"vertex", 2}, {"rotate", 1080}}, {{"vertex", 3}, {"rotate", 1080}}}}}}},
          {"output", {{"mesh", (dir / "sq.####.obj").string()}, {"report", (dir / "report.json").string()}}}};
}

}  // namespace

// Thesis 4.3.3: keys blend theta linearly and unwrapped. Every corner of the square turned by 1080
// degrees makes every frame a rotation about the anchor (a similarity: the same rotation on the
// whole boundary), 90 degrees further each frame; were theta reduced modulo 2 pi, every frame would
// be the identity. The rotation itself is the oracle.
TEST_CASE("conformal: a key turning the handles by 3 full turns produces every intermediate rotation") {
  const ScratchDir dir("conformal-jobs-three-turns");
  const CliResult r = run_deform("-q run " + write(dir, square_handles_job(dir)));
  INFO(r.out);
  REQUIRE(r.code == 0);
  const auto source = obj_points((dir / "sq.0001.obj").string());
  REQUIRE(source.size() > 20);
  const std::complex<double> centre(200, 200);
  for (int f = 1; f <= 13; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "sq.%04d.obj", f);
    const auto w = obj_points((dir / name).string());
    REQUIRE(w.size() == source.size());
    const std::complex<double> turn = std::polar(1.0, M_PI / 2 * (f - 1));  // 1080 degrees over 12 frames
    double worst = 0;
    for (size_t i = 0; i < w.size(); ++i) worst = std::max(worst, std::abs(w[i] - (centre + turn * (source[i] - centre))));
    INFO("frame " << f);
    CHECK(worst < 1e-3);  // pixels, on a 200 px square
  }
  const json report = json::parse(deform::read_file_bytes((dir / "report.json").string()));
  REQUIRE(report["frames"].size() == 13);
  for (const json& fr : report["frames"]) {
    CHECK(fr["quality"]["min_abs_derivative"].get<double>() > 0.99);
    CHECK(fr["quality"]["folds"] == 0);
  }
}

// Thesis 4.7.1: a corner turned and another opened; the mapped boundary follows the prescribed
// directions on every edge (the report's per-edge deviation), and f' never vanishes.
TEST_CASE("conformal: rotational handles on the square config meet the prescribed edge directions") {
  const json report = run_config("square-handles-conformal", ScratchDir("conformal-jobs-square-handles"));
  for (const json& fr : report["frames"]) {
    INFO("frame " << fr["frame"]);
    CHECK(fr["quality"]["edge_direction_error_deg_max"].get<double>() < 0.5);
    CHECK(fr["quality"]["min_abs_derivative"].get<double>() > 0);
    CHECK(fr["quality"]["folds"] == 0);
  }
}

// Figure 4.9: the sinusoidal bar onto a triangle, with harmonic and Cauchy-Green beside it. The
// conformal map's figures are printed beside the others'; min |f'| > 0 in every frame is required.
TEST_CASE("bar to triangle: conformal, harmonic and Cauchy-Green figures side by side") {
  const json conformal = run_config("bar-triangle-conformal", ScratchDir("conformal-jobs-bar-conformal"));
  const json harmonic = run_config("bar-triangle-harmonic", ScratchDir("conformal-jobs-bar-harmonic"));
  const json cauchy = run_config("bar-triangle-cauchy-green", ScratchDir("conformal-jobs-bar-cauchy-green"));
  for (const json& fr : conformal["frames"]) {
    INFO("frame " << fr["frame"]);
    CHECK(fr["quality"]["min_abs_derivative"].get<double>() > 0);
    CHECK(fr["quality"]["folds"] == 0);  // 8 at the last frame before the corner-aware quadrature of f'
    // every edge not into the bar's two flattened corners (0 and 16: edges 33, 0, 15, 16) is straight
    // with its prescribed direction (tests/conformal/test_bar_triangle.cpp: 0.83 degrees at worst)
    const std::vector<double> dev = fr["quality"]["edge_direction_error_deg"].get<std::vector<double>>();
    REQUIRE(dev.size() == 34);
    for (size_t e = 0; e < dev.size(); ++e)
      if (e != 33 && e != 0 && e != 15 && e != 16) CHECK(dev[e] < 1.0);
  }
  const json& c = conformal["frames"].back()["quality"];
  const json& h = harmonic["frames"].back()["quality"];
  const json& g = cauchy["frames"].back()["quality"];
  WARN("bar to triangle, last frame: conformal edge direction error max " << c["edge_direction_error_deg_max"]
       << " deg, min |f'| " << c["min_abs_derivative"] << ", folds " << c["folds"] << ", distortion mean "
       << c["conformal_distortion_mean"] << "; harmonic fit max " << h["fit_max"] << " px, distortion mean "
       << h["conformal_distortion_mean"] << ", folds " << h["folds"] << "; cauchy-green fit max " << g["fit_max"]
       << " px, min |g'| " << g["min_abs_derivative"] << ", folds " << g["folds"]);
  // Harmonic coordinates interpolate the target cage (to the Dirichlet fit's residual); Cauchy-Green does not.
  CHECK(h["fit_max"].get<double>() < 0.05);
  CHECK(g["fit_max"].get<double>() > 10 * h["fit_max"].get<double>());
}

TEST_CASE("automatic refinement: an unmet tolerance is warned with /tolerance and /refine, from a cached entry too") {
  const ScratchDir dir("conformal-jobs-auto-tolerance");
  json j = square_handles_job(dir);
  j["refine"] = {{"mode", "automatic"}, {"max_functions", 64}};
  j["tolerance"] = 0.5;  // met by the first candidate
  const CliResult met = run_deform("run " + write(dir, j));
  INFO(met.out);
  REQUIRE(met.code == 0);
  CHECK_FALSE(has(met.out, "/tolerance"));
  j["tolerance"] = 1e-12;  // beyond any candidate of s <= 64
  const std::string job = write(dir, j);
  for (const char* pass : {"computed", "cached"}) {
    const CliResult r = run_deform("run " + job);
    INFO(pass << ": " << r.out);
    REQUIRE(r.code == 0);
    CHECK(has(r.out, "warning"));
    CHECK(has(r.out, "/tolerance"));
    CHECK(has(r.out, "/refine"));
  }
  const json report = json::parse(deform::read_file_bytes((dir / "report.json").string()));
  CHECK(report["precompute"]["refinement"]["met"] == false);
  CHECK(report["precompute"]["refinement"]["s"].get<int>() <= 64);
}

TEST_CASE("riemann: the horse silhouette lands on the disk of its area around the centre") {
  const ScratchDir dir("conformal-jobs-riemann");
  const json report = run_config("horse-riemann", dir);
  const double radius = report["precompute"]["disk"]["radius"];
  const std::complex<double> centre(report["precompute"]["disk"]["centre"][0].get<double>(),
                                    report["precompute"]["disk"]["centre"][1].get<double>());
  CHECK(report["precompute"]["boundary_modulus_error"].get<double>() < 1e-2);
  const auto w = obj_points((dir / "f.0001.obj").string());
  REQUIRE(w.size() > 100);
  double outside = 0;
  for (const auto& p : w) outside = std::max(outside, std::abs(p - centre) / radius - 1);
  CHECK(outside < 1e-2);  // every point within the disk, up to the boundary residual
}

TEST_CASE("bad conformal and riemann input is refused with the JSON path and exit 2") {
  const ScratchDir dir("conformal-jobs-bad");
  const auto refused = [&](const json& j, const std::string& message) {
    const CliResult r = run_deform("validate " + write(dir, j));
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, message));
  };
  SECTION("a singular vertex index out of range") {
    json j = square_handles_job(dir);
    j["singular"] = {0, 1, 4};
    j["keys"][1]["handles"] = {{{"vertex", 0}, {"rotate", 10}}};
    refused(j, "/singular/2: vertex 4 is out of range: the cage has 4 vertices (0..3)");
  }
  SECTION("a repeated singular vertex") {
    json j = square_handles_job(dir);
    j["singular"] = {0, 2, 2};
    j["keys"][1]["handles"] = {{{"vertex", 0}, {"rotate", 10}}};
    refused(j, "/singular/2: vertex 2 is listed twice");
  }
  SECTION("a key with more handles (two angles each) than singular vertices") {
    json j = square_handles_job(dir);
    j["singular"] = {0, 1};
    refused(j, "/keys/1/handles: has 4 handles (two angles each); there are 2 singular vertices");
  }
  SECTION("a handle at a vertex that is not singular") {
    json j = square_handles_job(dir);
    j["singular"] = {0, 1};
    j["keys"][1]["handles"] = {{{"vertex", 3}, {"rotate", 10}}};
    refused(j, "/keys/1/handles/0/vertex: vertex 3 is not singular");
  }
  SECTION("a target cage key with the wrong number of edge tensions") {
    json j = config("bar-triangle-conformal");
    j["keys"][1]["tension"] = {1, 2, 3};
    j["output"] = {{"mesh", (dir / "b.####.obj").string()}};
    refused(j, "/keys/1/tension: has 3 tensions; the cage has 34 edges");
  }
  SECTION("an anchor point outside the cage") {
    json j = square_handles_job(dir);
    j["anchor"]["point"] = {350, 200};
    refused(j, "/anchor/point: (350, 200) is not inside the cage");
  }
  SECTION("a Riemann centre outside the cage") {
    json j = config("horse-riemann");
    j["centre"] = {5, 5};
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/centre: (5, 5) is not inside the cage");
  }
  // issue 19: "a job without a disk" is an inverse whose cage is not the disk (vertices on one circle
  // about /centre), or one without the shape the disk maps back onto
  SECTION("an inverse Riemann map of a cage that is no disk") {
    json j = config("disk-to-l-riemann");
    j["cage"]["points"] = {{100, 100}, {300, 100}, {300, 300}, {150, 300}};  // not on one circle about (200, 200)
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/inverse: the job has no disk: with /inverse the cage must be the disk");
  }
  SECTION("an inverse Riemann map without a target shape") {
    json j = config("disk-to-l-riemann");
    j.erase("target_shape");
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/inverse: an inverse Riemann map needs the shape the disk maps back onto");
  }
  SECTION("a normalisation point off the boundary") {
    json j = config("l-to-l-riemann");
    j["normalise"]["boundary_point"] = {300.5, 150};
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/normalise/boundary_point: (300.5, 150) is 0.5 px from the cage's boundary");
  }
  SECTION("a target shape's normalisation point off its boundary, and its centre outside it") {
    json j = config("l-to-l-riemann");
    j["target_shape"]["boundary_point"] = {250, 250};
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/target_shape/boundary_point: (250, 250) is");
    j = config("l-to-l-riemann");
    j["target_shape"]["centre"] = {700, 700};
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/target_shape/centre: (700, 700) is not strictly inside");
  }
  SECTION("an unknown Riemann formula") {
    json j = config("horse-riemann");
    j["riemann_formula"] = "eq4.8";
    j["output"] = {{"mesh", (dir / "r.####.obj").string()}};
    refused(j, "/riemann_formula");
  }
}

namespace {
// The `vt` lines of an OBJ written by deform: the source (rest) position of every vertex, in pixels.
std::vector<std::complex<double>> obj_texture_points(const std::string& path) { return obj_pairs(path, "vt"); }
double max_distance(const std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
}  // namespace

// Issue 19, through the job. The disk's boundary point 1 (the 48-gon's vertex 0, (300, 200)) lands on
// the L's normalisation point (300, 150). An L onto a 1.5x larger L, centres and normalisation points
// corresponding: the composition of one Riemann map and the other's inverse is the similarity
// w = 1.5 (z - (150, 150)) + (400, 400) (the Riemann map is unique given f(c) = 0 and f(b) = 1). A square
// onto the L: every point lies in the L, none in its notch (200, 300]^2, and the square's normalisation
// point (a cage vertex where its edge is split) lands on the L's.
TEST_CASE("riemann target_shape and inverse: the disk and the square land on the L, an L onto a larger L is a similarity") {
  const ScratchDir dir("conformal-jobs-riemann-target");
  run_config("disk-to-l-riemann", dir / "disk");
  const auto d = obj_points((dir / "disk" / "f.0001.obj").string());
  REQUIRE(d.size() > 100);
  CHECK(std::abs(d[0] - std::complex<double>(300, 150)) < 1e-9);

  run_config("l-to-l-riemann", dir / "l");
  const auto l = obj_points((dir / "l" / "f.0001.obj").string());
  const auto rest = obj_texture_points((dir / "l" / "f.0001.obj").string());  // the source points
  REQUIRE(l.size() > 100);
  REQUIRE(rest.size() == l.size());
  double worst = 0;
  for (size_t i = 0; i < l.size(); ++i)
    worst = std::max(worst, std::abs(l[i] - (1.5 * (rest[i] - std::complex<double>(150, 150)) + std::complex<double>(400, 400))));
  std::printf("L onto the 1.5x L: max distance from the similarity %.3g px\n", worst);
  CHECK(worst < 1e-3);

  json j = config("l-to-l-riemann");
  j["cage"]["points"] = {{100, 100}, {300, 100}, {300, 200}, {300, 300}, {100, 300}};  // the square, split at (300, 200)
  j["centre"] = {200, 200};
  j["normalise"]["boundary_point"] = {300, 200};
  j["target_shape"]["points"] = {{100, 100}, {300, 100}, {300, 200}, {200, 200}, {200, 300}, {100, 300}};
  j["target_shape"]["centre"] = {150, 150};
  j["target_shape"]["boundary_point"] = {300, 150};
  run_changed("l-to-l-riemann", j, dir / "square");
  const auto s = obj_points((dir / "square" / "f.0001.obj").string());
  REQUIRE(s.size() > 100);
  int notch = 0, outside = 0;
  for (const auto& p : s) {
    notch += p.real() > 200 + 1e-9 && p.imag() > 200 + 1e-9;
    outside += p.real() < 100 - 1e-9 || p.real() > 300 + 1e-9 || p.imag() < 100 - 1e-9 || p.imag() > 300 + 1e-9;
  }
  CHECK(notch == 0);
  CHECK(outside == 0);
  CHECK(std::abs(s[2] - std::complex<double>(300, 150)) < 1e-9);
}

// The selectable thesis variants (issue 19) against the defaults: eq. 4.7's antiderivative agrees
// with the boundary integral to the accuracy 4.7 allows at corners (~50-100x the default's error,
// conformal_map.hpp) and is not the same map; eq. 4.9 evaluated directly is the blend on a square
// (uncrowded: the blend is eq. 4.9 there), and on the horse it folds triangles where the blend folds none.
TEST_CASE("the eq. 4.7 antiderivative and the direct eq. 4.9 Riemann map: agree where they should, differ where they should") {
  const ScratchDir dir("conformal-jobs-variants");
  run_config("square-handles-conformal", dir / "default");
  json j = config("square-handles-conformal");
  j["antiderivative"] = "eq4.7";
  run_changed("square-handles-conformal", j, dir / "eq47");
  const double conformal = max_distance(obj_points((dir / "default" / "f.0006.obj").string()),
                                        obj_points((dir / "eq47" / "f.0006.obj").string()));
  std::printf("square handles, frame 6: eq. 4.7 against the boundary integral, max %.3g px\n", conformal);
  CHECK(conformal > 1e-9);
  CHECK(conformal < 2.0);

  json sq = config("l-to-l-riemann");
  sq.erase("target_shape");
  sq.erase("normalise");
  sq["cage"]["points"] = {{100, 100}, {300, 100}, {300, 300}, {100, 300}};
  sq["centre"] = {200, 200};
  sq["refine"]["pieces"] = 200;
  sq["samples"] = 16;
  run_changed("l-to-l-riemann", sq, dir / "blend");
  sq["riemann_formula"] = "direct-eq4.9";
  const json direct = run_changed("l-to-l-riemann", sq, dir / "direct");
  const auto pb = obj_points((dir / "blend" / "f.0001.obj").string());
  const auto pd = obj_points((dir / "direct" / "f.0001.obj").string());
  // away from the boundary the blend is eq. 4.9 itself; on the boundary the blend is the log derivative
  double inside = 0;
  for (size_t i = 0; i < pb.size(); ++i)
    if (std::abs(pb[i] - std::complex<double>(200, 200)) < 0.8 * 112.8) inside = std::max(inside, std::abs(pb[i] - pd[i]));
  CHECK(inside < 1e-9);
  CHECK(direct["frames"][0]["quality"]["folds"].get<int>() == 0);

  json horse = config("horse-riemann");
  horse["riemann_formula"] = "direct-eq4.9";
  const json hd = run_changed("horse-riemann", horse, dir / "horse");
  std::printf("horse, direct eq. 4.9: %d folds\n", hd["frames"][0]["quality"]["folds"].get<int>());
  CHECK(hd["frames"][0]["quality"]["folds"].get<int>() > 0);
}
