// The jobs of configs/: each validates (C++ validator and configs/schema.json) and runs, and the figures
// of the thesis they reproduce hold. Every run is a copy of the config in a scratch folder (inputs
// resolved from configs/, outputs and cache in the scratch), never into the source tree's out/.
#include <catch2/catch.hpp>

#include <filesystem>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::config_jobs;
using deform_test::kConfigsDir;
using deform_test::read_json;
using deform_test::relocated_config;
using deform_test::run_deform;
using deform_test::ScratchDir;
using deform_test::write_config_copy;

namespace {
// A copy of a config job (`job`, from relocated_config, perhaps changed) run through deform from
// `dir`, its outputs (meshes and report only: no images) under `stem`; returns the report.
nlohmann::json run_config_copy(const nlohmann::json& job, const nlohmann::json& output, const fs::path& dir,
                               const std::string& stem) {
  const std::string path = write_config_copy(job, output, dir, stem, false);
  const CliResult r = run_deform("-q --cache " + (dir / "cache").string() + " run " + path);
  INFO(r.out);
  REQUIRE(r.code == 0);
  return read_json(dir / (stem + ".json"));
}

// The frames of a job file and the outputs of each, as `deform run --dry-run` resolves them.
std::map<int, std::vector<std::string>> dry_run_frames(const std::string& job) {
  const CliResult r = run_deform("-q run --dry-run " + job);
  INFO(r.out);
  REQUIRE(r.code == 0);
  std::map<int, std::vector<std::string>> frames;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("frame ", 0) != 0) continue;
    std::istringstream ls(line.substr(6));
    int f;
    char colon;
    ls >> f >> colon;
    std::vector<std::string>& outputs = frames[f];
    for (std::string o; ls >> o;) outputs.push_back(o);
  }
  return frames;
}

constexpr std::size_t kMaxFrames = 10;

// The frames of a config the suite runs: every frame of a job of at most kMaxFrames; of a longer one
// (the human jobs have 394) its first and last frames, its key frames, and frames evenly spaced
// between, kMaxFrames in all (more only if it has more keys).
std::vector<int> frames_to_run(const std::vector<int>& frames, const nlohmann::json& job) {
  if (frames.size() <= kMaxFrames) return frames;
  std::set<int> pick = {frames.front(), frames.back()};
  if (job.contains("keys"))
    for (const auto& k : job["keys"]) pick.insert(k["frame"].get<int>());
  const std::size_t n = frames.size();
  for (std::size_t i = 0; i < kMaxFrames && pick.size() < kMaxFrames; ++i) pick.insert(frames[i * (n - 1) / (kMaxFrames - 1)]);
  return {pick.begin(), pick.end()};
}

std::string frame_list(const std::vector<int>& frames) {
  std::string s;
  for (int f : frames) s += (s.empty() ? "" : ",") + std::to_string(f);
  return s;
}
}  // namespace

// Every job in configs/ validates as it is (C++ validator and configs/schema.json), and a copy of it
// runs: all its frames, or a bounded subset of a long job (frames_to_run), each output of each frame
// written and the report listing exactly those frames.
TEST_CASE("every job in configs/ validates against the schema and the C++ validator, and runs its first, key and last frames") {
  const std::vector<fs::path> jobs = config_jobs();
  REQUIRE(jobs.size() >= 8);
  // Jobs on Debian's data packages read the meshes data-gen/ extracts into out/data/.
  REQUIRE(std::system(("bash " + (fs::path(DEFORM_SOURCE_DIR) / "data-gen/debian_data.sh").string()).c_str()) == 0);
  // The schema check uses Debian's python3-jsonschema (installed by scripts/install_deps.sh).
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "[jsonschema.validate(json.load(open(f)), s) for f in sys.argv[2:]]\" " +
                         (kConfigsDir / "schema.json").string();
  std::string all;
  for (const auto& j : jobs) all += " " + j.string();
  CHECK(std::system((py + all).c_str()) == 0);
  const ScratchDir dir("configs");
  for (const auto& config : jobs) {
    INFO(config.string());
    const CliResult v = run_deform("validate " + config.string());
    INFO(v.out);
    CHECK(v.code == 0);
    const std::string stem = config.stem().string();
    const nlohmann::json original = read_json(config);
    const std::string job = write_config_copy(relocated_config(config), original["output"], dir / stem, stem);
    const auto outputs = dry_run_frames(job);
    std::vector<int> frames;
    for (const auto& [f, files] : outputs) frames.push_back(f);
    REQUIRE(!frames.empty());
    const std::vector<int> run = frames_to_run(frames, original);
    INFO("frames " << frame_list(run) << " of " << frames.size());
    const CliResult r = run_deform("-q --cache " + (dir / "cache").string() + " run --frames " + frame_list(run) + " " + job);
    INFO(r.out);
    CHECK(r.code == 0);
    for (int f : run)
      for (const auto& file : outputs.at(f)) CHECK(fs::is_regular_file(file));
    if (!original["output"].contains("report")) continue;
    std::vector<int> reported;
    const nlohmann::json report = read_json(dir / stem / (stem + ".json"));
    for (const auto& f : report["frames"]) reported.push_back(f["frame"].get<int>());
    std::sort(reported.begin(), reported.end());
    CHECK(reported == run);
  }
}

TEST_CASE("the schema refuses what the C++ validator refuses: an unknown field, a bad method") {
  const fs::path configs = kConfigsDir;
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
  const ScratchDir dir("configs-fit");
  int compared = 0;
  for (const fs::path& config : config_jobs()) {
    const nlohmann::json original = read_json(config);
    if (original["kind"] != "planar" || (original["method"] != "cauchy-green" && original["method"] != "szego")) continue;
    const nlohmann::json job = relocated_config(config);
    std::map<std::string, std::vector<double>> fit, mean;
    for (const char* method : {"cauchy-green", "szego"}) {
      nlohmann::json j = job;
      j["method"] = method;
      const auto report = run_config_copy(j, original["output"], dir, config.stem().string() + "-" + method);
      for (const auto& f : report["frames"]) {
        fit[method].push_back(f["quality"]["fit_rms"].get<double>());
        mean[method].push_back(f["quality"]["fit_mean"].get<double>());
      }
    }
    REQUIRE(fit["szego"].size() == fit["cauchy-green"].size());
    for (size_t i = 0; i < fit["szego"].size(); ++i) {
      INFO(config.filename().string() << " frame " << i + 1 << ": RMS fit cauchy-green " << fit["cauchy-green"][i]
                                        << " px, szego " << fit["szego"][i] << " px");
      CHECK(fit["szego"][i] <= fit["cauchy-green"][i] + 1e-9);
    }
    WARN(config.filename().string() << ": last frame fit RMS cauchy-green " << fit["cauchy-green"].back()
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
  const ScratchDir dir("configs-riemann-folds");
  int checked = 0;
  for (const fs::path& config : config_jobs()) {
    const nlohmann::json original = read_json(config);
    if (original["kind"] != "planar" || original["method"] != "riemann") continue;
    const std::string stem = config.stem().string();
    const auto report = run_config_copy(relocated_config(config), original["output"], dir, stem);
    for (const auto& f : report["frames"]) {
      INFO(stem << " frame " << f["frame"] << ": " << f["quality"].dump());
      CHECK(f["quality"]["folds"].get<int>() == 0);
      CHECK(f["quality"]["triangle_scale_min"].get<double>() > 0);
    }
    // .at(): operator[] of a const json on a missing key is undefined (an inverse job maps no cage and
    // has no boundary_modulus_error; ASan caught the read)
    const nlohmann::json& pre = report.at("precompute");
    if (pre.contains("boundary_modulus_error"))
      WARN(stem << ": boundary_modulus_error " << pre.at("boundary_modulus_error"));
    else
      WARN(stem << ": no boundary_modulus_error (the job maps no cage onto the disk)");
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
  const ScratchDir dir("configs-giraffe");
  std::map<std::string, double> inner_motion;
  for (const char* method : {"p2p", "mls"}) {
    const fs::path config = kConfigsDir / (std::string("giraffe-") + method + ".json");
    run_config_copy(relocated_config(config), read_json(config)["output"], dir, method);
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
// command that makes it (inputs_from); nothing points outside the checkout, and every input exists.
TEST_CASE("every config reads only the repository, Debian packages, or generated inputs it names the maker of") {
  const fs::path src = fs::weakly_canonical(fs::path(DEFORM_SOURCE_DIR));
  const fs::path configs = src / "configs";
  int inputs = 0;
  for (const fs::path& config : config_jobs()) {
    INFO(config.string());
    const nlohmann::json j = read_json(config);
    for (const auto& f : deform_test::job_inputs(j)) {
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
    CHECK_NOTHROW(relocated_config(config));  // every input is there, or the message names its maker
  }
  CHECK(inputs > 20);
}
