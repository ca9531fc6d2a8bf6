#include <catch2/catch.hpp>

#include <filesystem>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;

namespace {
// A copy of a config job with its image path made absolute and its outputs (meshes, report) moved
// into `dir` under `stem`, run through deform; returns the report.
nlohmann::json run_config_copy(const fs::path& configs, nlohmann::json j, const fs::path& dir, const std::string& stem) {
  if (j.contains("image")) j["image"] = (configs / j["image"].get<std::string>()).lexically_normal().string();
  j["output"] = {{"mesh", (dir / (stem + ".####.obj")).string()}, {"report", (dir / (stem + ".json")).string()}};
  const std::string path = (dir / (stem + "-job.json")).string();
  deform::write_text_atomic(path, j.dump());
  REQUIRE(run_deform("-q run " + path).code == 0);
  return nlohmann::json::parse(deform::read_file_bytes((dir / (stem + ".json")).string()));
}
}  // namespace

// Every job in configs/ must validate (C++ validator and configs/schema.json) and run.
TEST_CASE("every job in configs/ validates against the schema and the C++ validator, and runs") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  std::vector<fs::path> jobs;
  for (const auto& e : fs::directory_iterator(configs))
    if (e.path().extension() == ".json" && e.path().filename() != "schema.json") jobs.push_back(e.path());
  std::sort(jobs.begin(), jobs.end());
  REQUIRE(jobs.size() >= 8);
  // Jobs on Debian's data packages read the meshes data-gen/ extracts into out/data/.
  REQUIRE(std::system(("bash " + (fs::path(DEFORM_SOURCE_DIR) / "data-gen/debian_data.sh").string()).c_str()) == 0);
  // The schema check uses Debian's python3-jsonschema (installed by scripts/install_deps.sh).
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "[jsonschema.validate(json.load(open(f)), s) for f in sys.argv[2:]]\" " +
                         (configs / "schema.json").string();
  std::string all;
  for (const auto& j : jobs) all += " " + j.string();
  CHECK(std::system((py + all).c_str()) == 0);
  const fs::path cache = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "configs-cache";
  for (const auto& j : jobs) {
    INFO(j.string());
    const CliResult v = run_deform("validate " + j.string());
    CHECK(v.code == 0);
    const CliResult r = run_deform("-q --cache " + cache.string() + " run " + j.string());
    INFO(r.out);
    CHECK(r.code == 0);
  }
}

TEST_CASE("the schema refuses what the C++ validator refuses: an unknown field, a bad method") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  const fs::path dir = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "schema";
  fs::create_directories(dir);
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "j=json.load(open(sys.argv[2])); j.update(json.loads(sys.argv[3])); "
                         "jsonschema.validate(j, s)\" " + (configs / "schema.json").string() + " " +
                         (configs / "human-poisson.json").string() + " ";
  CHECK(std::system((py + "'{}'").c_str()) == 0);
  CHECK(std::system((py + "'{\"metod\": \"lbs\"}' 2>/dev/null").c_str()) != 0);
  CHECK(std::system((py + "'{\"method\": \"szego\"}' 2>/dev/null").c_str()) != 0);
  CHECK(std::system((py + "'{\"cutoff\": 0}' 2>/dev/null").c_str()) != 0);
}

// Issue 3: Szegő fits the target cage at least as well as Cauchy-Green, on every cage config. Both
// runs of each config report the boundary fit per frame; the RMS fit, the L2 correspondence error
// that eq. 3.10 minimizes (on the same boundary samples), is compared frame by frame. The mean
// distance is not what Szegő minimizes and may be worse: on bar-triangle-cauchy-green (Figure 4.9)
// Szegő's mean is 2% above Cauchy-Green's in every frame while its RMS is 4% below; both are printed.
TEST_CASE("on every cage config, Szegő's boundary fit is at least as good as Cauchy-Green's") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  const fs::path dir = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "fit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  int compared = 0;
  for (const auto& e : fs::directory_iterator(configs)) {
    if (e.path().extension() != ".json" || e.path().filename() == "schema.json") continue;
    nlohmann::json job = nlohmann::json::parse(deform::read_file_bytes(e.path().string()));
    if (job["kind"] != "planar" || (job["method"] != "cauchy-green" && job["method"] != "szego")) continue;
    std::map<std::string, std::vector<double>> fit, mean;
    for (const char* method : {"cauchy-green", "szego"}) {
      nlohmann::json j = job;
      j["method"] = method;
      const auto report = run_config_copy(configs, j, dir, e.path().stem().string() + "-" + method);
      for (const auto& f : report["frames"]) {
        fit[method].push_back(f["quality"]["fit_rms"].get<double>());
        mean[method].push_back(f["quality"]["fit_mean"].get<double>());
      }
    }
    REQUIRE(fit["szego"].size() == fit["cauchy-green"].size());
    for (size_t i = 0; i < fit["szego"].size(); ++i) {
      INFO(e.path().filename().string() << " frame " << i + 1 << ": RMS fit cauchy-green " << fit["cauchy-green"][i]
                                        << " px, szego " << fit["szego"][i] << " px");
      CHECK(fit["szego"][i] <= fit["cauchy-green"][i] + 1e-9);
    }
    WARN(e.path().filename().string() << ": last frame fit RMS cauchy-green " << fit["cauchy-green"].back()
                                      << " px, szego " << fit["szego"].back() << " px; mean cauchy-green "
                                      << mean["cauchy-green"].back() << " px, szego " << mean["szego"].back() << " px");
    ++compared;
  }
  CHECK(compared >= 2);
}

// Issue 9: the Riemann map of a real silhouette folds no triangle. On the horse the map crowds
// (|f'| ~ 4e-8 per pixel at the hooves): eq. 4.9 evaluated directly folded 51 of 4188 triangles
// there, the map from its log derivative none (conformal/riemann_map.hpp). Every riemann config,
// every frame.
TEST_CASE("every riemann config maps its triangulation without a fold") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  const fs::path dir = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "riemann-folds";
  fs::remove_all(dir);
  fs::create_directories(dir);
  int checked = 0;
  for (const auto& e : fs::directory_iterator(configs)) {
    if (e.path().extension() != ".json" || e.path().filename() == "schema.json") continue;
    nlohmann::json j = nlohmann::json::parse(deform::read_file_bytes(e.path().string()));
    if (j["kind"] != "planar" || j["method"] != "riemann") continue;
    const std::string stem = e.path().stem().string();
    const auto report = run_config_copy(configs, j, dir, stem);
    for (const auto& f : report["frames"]) {
      INFO(stem << " frame " << f["frame"] << ": " << f["quality"].dump());
      CHECK(f["quality"]["folds"].get<int>() == 0);
      CHECK(f["quality"]["triangle_scale_min"].get<double>() > 0);
    }
    WARN(stem << ": boundary_modulus_error " << report["precompute"]["boundary_modulus_error"]);
    ++checked;
  }
  CHECK(checked >= 1);
}

namespace {
// Vertices (x, y) of an OBJ written by deform.
std::vector<std::array<double, 2>> obj_xy(const std::string& path) {
  std::vector<std::array<double, 2>> v;
  std::istringstream in(deform::read_file_bytes(path));
  std::string tag;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ls(line);
    double x, y;
    if ((ls >> tag >> x >> y) && tag == "v") v.push_back({x, y});
  }
  return v;
}
}  // namespace

// Thesis Figure 3.12: two hooves 35 px apart in the plane but far apart inside the shape. When one
// steps forward, MLS (Euclidean weights) drags the other leg along; P2P (Cauchy-type) does not.
TEST_CASE("giraffe: P2P keeps the inner leg in place where MLS drags it along (Figure 3.12)") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  const fs::path dir = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "giraffe";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::map<std::string, double> inner_motion;
  for (const char* method : {"p2p", "mls"}) {
    nlohmann::json j = nlohmann::json::parse(
        deform::read_file_bytes((configs / (std::string("giraffe-") + method + ".json")).string()));
    j["output"] = {{"mesh", (dir / (std::string(method) + ".####.obj")).string()}};
    const std::string path = (dir / (std::string(method) + ".json")).string();
    deform::write_text_atomic(path, j.dump());
    REQUIRE(run_deform("-q run " + path).code == 0);
    const auto a = obj_xy((dir / (std::string(method) + ".0001.obj")).string());
    const auto b = obj_xy((dir / (std::string(method) + ".0010.obj")).string());
    REQUIRE(a.size() == b.size());
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i][0] > 240 && a[i][0] < 262 && a[i][1] > 300 && a[i][1] < 370) {  // the inner front leg
        sum += std::hypot(b[i][0] - a[i][0], b[i][1] - a[i][1]);
        ++n;
      }
    REQUIRE(n > 10);
    inner_motion[method] = sum / n;
  }
  WARN("inner leg mean motion: p2p " << inner_motion["p2p"] << " px, mls " << inner_motion["mls"] << " px");
  CHECK(inner_motion["p2p"] < 4.0);
  CHECK(inner_motion["mls"] > 2.5 * inner_motion["p2p"]);
}

// A user's clone holds only the repository: every input a config reads is a committed file under data/,
// a file of an installed Debian package (/usr/...), or a generated file under out/ whose config names the
// command that makes it (inputs_from); nothing points outside the checkout.
TEST_CASE("every config reads only the repository, Debian packages, or generated inputs it names the maker of") {
  const fs::path src = fs::weakly_canonical(fs::path(DEFORM_SOURCE_DIR));
  const fs::path configs = src / "configs";
  int inputs = 0;
  for (const auto& e : fs::directory_iterator(configs)) {
    if (e.path().extension() != ".json" || e.path().filename() == "schema.json") continue;
    INFO(e.path().string());
    const nlohmann::json j = nlohmann::json::parse(deform::read_file_bytes(e.path().string()));
    std::vector<std::string> files;
    for (const char* k : {"rest", "skeleton", "handles", "image", "mesh"})
      if (j.contains(k) && j[k].is_string()) files.push_back(j[k]);
    if (j.contains("poses") && j["poses"].contains("dmat")) files.push_back(j["poses"]["dmat"]);
    if (j.contains("examples"))
      for (const auto& x : j["examples"])
        for (const char* k : {"mesh", "pose"})
          if (x.contains(k) && x[k].is_string()) files.push_back(x[k]);
    for (const auto& f : files) {
      const fs::path p = fs::weakly_canonical(fs::path(f).is_absolute() ? fs::path(f) : configs / f);
      INFO(p.string());
      const std::string s = p.string();
      const bool in_data = s.rfind((src / "data").string() + "/", 0) == 0;
      const bool debian = s.rfind("/usr/", 0) == 0;
      const bool generated = s.rfind((src / "out").string() + "/", 0) == 0 || s.rfind((src / "build").string() + "/", 0) == 0;
      CHECK((in_data || debian || generated));
      if (generated) CHECK(j.contains("inputs_from"));
      ++inputs;
    }
  }
  CHECK(inputs > 20);
}
