// The context method through `deform` (thesis 2.3.3-2.4): reproduction of the human's examples at
// their own poses (the method's defining property), the anchors stage and its export, and bad
// examples refused with exit 2.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <set>

#include "bending_arm_job.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/write_mesh.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;

namespace {
const std::string kHuman = DEFORM_DATA "/skinning/context-aware";


nlohmann::json human_context_job(const fs::path& dir, const std::string& poses, int examples = 4) {
  nlohmann::json j;
  j["kind"] = "skeletal";
  j["rest"] = kHuman + "/rest.obj";
  j["skeleton"] = kHuman + "/skeleton.tgf";
  j["handles"] = kHuman + "/handles.dmat";
  j["poses"]["dmat"] = poses;
  j["method"] = "context";
  j["examples"] = nlohmann::json::array();
  for (int e = 0; e < examples; ++e)
    j["examples"].push_back({{"mesh", kHuman + "/eg" + std::to_string(e) + ".obj"},
                             {"pose", kHuman + "/eg" + std::to_string(e) + ".dmat"}});
  j["output"]["mesh"] = (dir / "out" / "f.####.obj").string();
  j["cache"] = (dir / "cache").string();
  return j;
}

std::string write_job(const fs::path& dir, const nlohmann::json& j, const std::string& name = "job.json") {
  const std::string p = (dir / name).string();
  std::ofstream(p) << j.dump(2);
  return p;
}

/// The four example poses stacked as frames 1..4.
std::string stacked_example_poses(const fs::path& dir) {
  std::vector<Eigen::MatrixXd> q;
  Eigen::Index rows = 0;
  for (int e = 0; e < 4; ++e) q.push_back(deform::read_dmat(kHuman + "/eg" + std::to_string(e) + ".dmat")), rows += q.back().rows();
  Eigen::MatrixXd all(rows, 4);
  Eigen::Index r = 0;
  for (const auto& m : q) all.middleRows(r, m.rows()) = m, r += m.rows();
  const std::string p = (dir / "examples.dmat").string();
  deform::write_dmat(p, all);
  return p;
}

/// RMS vertex distance after removing the mean translation, over the bounding-box diagonal.
double rms_over_diagonal(const Eigen::MatrixXd& X, const Eigen::MatrixXd& E) {
  Eigen::MatrixXd D = X - E;
  D.rowwise() -= D.colwise().mean();
  const double diag = (E.colwise().maxCoeff() - E.colwise().minCoeff()).norm();
  return std::sqrt(D.squaredNorm() / double(E.rows())) / diag;
}
}  // namespace

TEST_CASE("context with all examples and 100% anchors reproduces each example at its pose (deform run)") {
  const ScratchDir dir("context-repro");
  const std::string poses = stacked_example_poses(dir);
  nlohmann::json j = human_context_job(dir, poses);
  j["anchors"]["fraction"] = 1.0;
  const CliResult r = run_deform("-q run " + write_job(dir, j));
  INFO(r.out);
  REQUIRE(r.code == 0);
  // Second oracle: Poisson stitching without examples at the same poses is far from the examples.
  nlohmann::json p = j;
  p["method"] = "poisson";
  p.erase("examples");
  p.erase("anchors");
  p["output"]["mesh"] = (dir / "poisson" / "f.####.obj").string();
  REQUIRE(run_deform("-q run " + write_job(dir, p, "poisson.json")).code == 0);
  for (int e = 0; e < 4; ++e) {
    char name[32];
    std::snprintf(name, sizeof name, "f.%04d.obj", e + 1);
    const Eigen::MatrixXd E = deform::read_mesh(kHuman + "/eg" + std::to_string(e) + ".obj").V;
    const double context = rms_over_diagonal(deform::read_mesh((dir / "out" / name).string()).V, E);
    const double poisson = rms_over_diagonal(deform::read_mesh((dir / "poisson" / name).string()).V, E);
    WARN("example " << e << ": RMS / diagonal context " << context << ", poisson " << poisson);
    CHECK(context < 1e-4);
    CHECK(poisson > 10 * context);
  }
}

TEST_CASE("2% anchors stay close to the 100% result at animation poses far from the examples (Figure 2.7)") {
  // Frames 41 and 361 of the animation were the farthest of 20 sampled frames: blending at the anchors
  // and spreading the blend gave 2.2e-3 and 3.0e-3 of the diagonal there; spreading the anchors' WPSD
  // weights and blending per face gives 1.3e-3 and 1.5e-3, and fitting the anchor values in
  // area-weighted least squares 1.16e-3 and 1.18e-3, refining them in vertex space through the
  // stitch 0.93e-3 and 0.86e-3: within the 1e-3 of the issue (docs/PERFORMANCE.md). Poisson without
  // examples is the second oracle: the examples must matter far more than the compression.
  const ScratchDir dir("context-compact");
  nlohmann::json j = human_context_job(dir, kHuman + "/pose.dmat");
  j["anchors"]["fraction"] = 1.0;
  REQUIRE(run_deform("-q run --frames 41,361 " + write_job(dir, j, "full.json")).code == 0);
  j["anchors"]["fraction"] = 0.02;
  j["output"]["mesh"] = (dir / "compact" / "f.####.obj").string();
  REQUIRE(run_deform("-q run --frames 41,361 " + write_job(dir, j, "compact.json")).code == 0);
  nlohmann::json p = j;
  p["method"] = "poisson";
  p.erase("examples");
  p.erase("anchors");
  p["output"]["mesh"] = (dir / "poisson" / "f.####.obj").string();
  REQUIRE(run_deform("-q run --frames 41,361 " + write_job(dir, p, "poisson.json")).code == 0);
  for (const char* name : {"f.0041.obj", "f.0361.obj"}) {
    const Eigen::MatrixXd full = deform::read_mesh((dir / "out" / name).string()).V;
    const double compact = rms_over_diagonal(deform::read_mesh((dir / "compact" / name).string()).V, full);
    const double poisson = rms_over_diagonal(deform::read_mesh((dir / "poisson" / name).string()).V, full);
    WARN(name << ": RMS / diagonal to 100% anchors: 2% " << compact << ", poisson " << poisson);
    CHECK(compact < 1e-3);
    CHECK(poisson > 3 * compact);
  }
}

TEST_CASE("deform anchors runs the stage once (cached); export anchors lists the chosen faces with errors") {
  const ScratchDir dir("context-anchors");
  nlohmann::json j = human_context_job(dir, kHuman + "/eg1.dmat");
  j["anchors"]["fraction"] = 0.02;
  const std::string job = write_job(dir, j);
  const CliResult a = run_deform("-v anchors " + job);
  INFO(a.out);
  REQUIRE(a.code == 0);
  CHECK(has(a.out, "cache store"));
  CHECK(has(a.out, "skeletal-anchors"));
  const CliResult b = run_deform("-v anchors " + job);
  CHECK(b.code == 0);
  CHECK_FALSE(has(b.out, "cache store"));
  const std::string out = (dir / "anchors.json").string();
  REQUIRE(run_deform("-q export anchors " + job + " -o " + out).code == 0);
  const nlohmann::json x = nlohmann::json::parse(std::ifstream(out));
  const auto faces = x["faces"].get<std::vector<int>>();
  CHECK(faces.size() == 738);  // 2% of 36,902
  CHECK(std::set<int>(faces.begin(), faces.end()).size() == faces.size());
  CHECK(x["error"].size() == faces.size());
  CHECK(x["stored_scalars"].get<long>() == 9L * 4 * 738);
  const auto kinds = x["kind"].get<std::vector<std::string>>();
  CHECK(std::count(kinds.begin(), kinds.end(), "rotation") > 100);
  CHECK(std::count(kinds.begin(), kinds.end(), "skew") > 100);
  // The solve reuses the cached stage and writes the frame.
  const CliResult s = run_deform("-v run " + job);
  CHECK(s.code == 0);
  CHECK_FALSE(has(s.out, "cache store"));
  // The Poisson factor is the poisson method's cached entry, not refactored per task.
  CHECK(has(s.out, "cache hit: " + (dir / "cache").string() + "/skeletal-poisson-"));
}

TEST_CASE("anchors.tolerance: stops before the budget within the tolerance; an unreachable one stops at the budget, warned") {
  const ScratchDir dir("context-tolerance");
  nlohmann::json j = human_context_job(dir, kHuman + "/eg1.dmat");
  // The human's example fields are rough (single faces of the folds turn by over a radian), so the
  // relative field error at 2% is about 0.7 (docs/PERFORMANCE.md); 0.9 is met with fewer anchors.
  j["anchors"] = {{"fraction", 0.02}, {"tolerance", 0.9}};
  const std::string job = write_job(dir, j);
  const CliResult a = run_deform("anchors " + job);
  INFO(a.out);
  REQUIRE(a.code == 0);
  CHECK(has(a.out, "relative field error"));
  CHECK_FALSE(has(a.out, "warning"));
  const std::string out = (dir / "met.json").string();
  REQUIRE(run_deform("-q export anchors " + job + " -o " + out).code == 0);
  const nlohmann::json x = nlohmann::json::parse(std::ifstream(out));
  CHECK(x["faces"].size() < 738);
  CHECK(x["tolerance_met"] == true);
  CHECK(x["field_error"].get<double>() <= 0.9);
  CHECK(x["field_error"].get<double>() > 0);
  j["anchors"]["tolerance"] = 0.01;
  const std::string job2 = write_job(dir, j, "unreachable.json");
  const CliResult b = run_deform("anchors " + job2);
  INFO(b.out);
  REQUIRE(b.code == 0);
  CHECK(has(b.out, "warning"));
  CHECK(has(b.out, "/anchors/tolerance"));
  const std::string out2 = (dir / "unmet.json").string();
  const CliResult e = run_deform("export anchors " + job2 + " -o " + out2);
  CHECK(e.code == 0);
  CHECK(has(e.out, "/anchors/tolerance"));  // warned again from the cached entry
  const nlohmann::json y = nlohmann::json::parse(std::ifstream(out2));
  CHECK(y["faces"].size() == 738);
  CHECK(y["tolerance_met"] == false);
  CHECK(y["field_error"].get<double>() > 0.01);
}

TEST_CASE("bad examples are refused alike by validate and anchors: exit 2, naming the file and the JSON path") {
  const ScratchDir dir("context-bad");
  const deform::TriMesh rest = deform::read_mesh(kHuman + "/rest.obj");
  auto run_with = [&](const nlohmann::json& example, const std::string& name, const std::string& command) {
    nlohmann::json j = human_context_job(dir, kHuman + "/eg1.dmat", 0);
    j["examples"] = nlohmann::json::array({{{"mesh", kHuman + "/eg2.obj"}, {"pose", kHuman + "/eg2.dmat"}}, example});
    return run_deform("-q " + command + " " + write_job(dir, j, name + ".json"));
  };
  // `validate` goes through the anchors stage's loading and checks: the same message, before any work.
  auto refused = [&](const nlohmann::json& example, const std::string& name, const std::vector<std::string>& parts) {
    const CliResult v = run_with(example, name, "validate"), a = run_with(example, name, "anchors");
    INFO("validate: " << v.out << "anchors: " << a.out);
    CHECK(v.code == 2);
    CHECK(a.code == 2);
    CHECK(v.out == a.out);
    CHECK(has(v.out, "/examples/1/"));
    for (const std::string& p : parts) CHECK(has(v.out, p));
  };
  SECTION("different vertex count") {
    refused({{"mesh", DEFORM_DATA "/skinning/hand/rest.obj"}, {"pose", kHuman + "/eg0.dmat"}}, "count",
            {"hand/rest.obj", "vertices", "/examples/1/mesh"});
  }
  SECTION("different connectivity") {
    Eigen::MatrixXi F = rest.F;
    // Same surface, one face's corners listed from another corner: per-face data would not line up.
    F.row(10) << rest.F(10, 1), rest.F(10, 2), rest.F(10, 0);
    const std::string mesh = (dir / "flipped.obj").string();
    deform::write_mesh(mesh, deform::read_mesh(kHuman + "/eg0.obj").V, F);
    refused({{"mesh", mesh}, {"pose", kHuman + "/eg0.dmat"}}, "connectivity", {"flipped.obj", "faces differ", "/examples/1/mesh"});
  }
  SECTION("an example pose with the wrong bone count") {
    refused({{"mesh", kHuman + "/eg0.obj"}, {"pose", DEFORM_DATA "/skinning/hand/pose_target.dmat"}}, "bones",
            {"pose_target.dmat", "28 bones", "/examples/1/pose"});
  }
  SECTION("inline rotation vectors with the wrong bone count") {
    refused({{"mesh", kHuman + "/eg0.obj"}, {"pose", {{0, 0, 10}, {0, 0, 0}}}}, "inline", {"/examples/1/pose", "28 bones"});
  }
  SECTION("an example at the rest pose") {
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(28, 4);
    q.col(3).setOnes();
    const std::string pose = (dir / "identity.dmat").string();
    deform::write_dmat(pose, q);
    refused({{"mesh", kHuman + "/eg0.obj"}, {"pose", pose}}, "rest", {"/examples/1/pose", "rest pose"});
  }
  SECTION("degenerate example faces") {
    Eigen::MatrixXd V = deform::read_mesh(kHuman + "/eg0.obj").V;
    V.row(rest.F(5, 1)) = V.row(rest.F(5, 0));
    const std::string mesh = (dir / "collapsed.obj").string();
    deform::write_mesh(mesh, V, rest.F);
    refused({{"mesh", mesh}, {"pose", kHuman + "/eg0.dmat"}}, "degenerate", {"collapsed.obj", "degenerate", "/examples/1/mesh"});
  }
  SECTION("a missing example mesh or pose file") {
    refused({{"mesh", (dir / "nowhere.obj").string()}, {"pose", kHuman + "/eg0.dmat"}}, "missing-mesh",
            {"nowhere.obj", "/examples/1/mesh"});
    refused({{"mesh", kHuman + "/eg0.obj"}, {"pose", (dir / "nowhere.dmat").string()}}, "missing-pose",
            {"nowhere.dmat", "/examples/1/pose"});
  }
  SECTION("both a fraction and a count of anchors") {
    nlohmann::json j = human_context_job(dir, kHuman + "/eg1.dmat", 1);
    j["anchors"] = {{"fraction", 0.02}, {"count", 10}};
    const CliResult r = run_deform("-q validate " + write_job(dir, j, "both.json"));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/anchors"));
  }
  SECTION("no output file is left by a refused job") {
    const CliResult r = run_with({{"mesh", DEFORM_DATA "/skinning/hand/rest.obj"}, {"pose", kHuman + "/eg0.dmat"}}, "nothing", "run");
    CHECK(r.code == 2);
    CHECK_FALSE(fs::exists(dir / "out"));
  }
  SECTION("good examples validate (exit 0) and are counted") {
    nlohmann::json j = human_context_job(dir, kHuman + "/eg1.dmat");
    const CliResult r = run_deform("validate " + write_job(dir, j, "good.json"));
    CHECK(r.code == 0);
    CHECK(has(r.out, "\"examples\": 4"));
  }
}

TEST_CASE("bending arm (data-gen): beyond the examples context follows the ground truth, poisson does not") {
  const ScratchDir dir("context-arm");
  const std::string W = deform_test::bending_arm_data(dir);
  const std::string context_job = deform_test::bending_arm_job(dir, W, "context", {45, 90}, {120, 135}, "context", 0.05);
  const std::string poisson_job = deform_test::bending_arm_job(dir, W, "poisson", {}, {120, 135}, "poisson");
  REQUIRE(run_deform("-q run " + context_job).code == 0);
  REQUIRE(run_deform("-q run " + poisson_job).code == 0);
  for (int f = 1; f <= 2; ++f) {
    const Eigen::MatrixXd T = deform::read_mesh(W + (f == 1 ? "truth120.obj" : "truth135.obj")).V;
    const double context = rms_over_diagonal(deform_test::bending_arm_frame(dir, "context", f), T);
    const double poisson = rms_over_diagonal(deform_test::bending_arm_frame(dir, "poisson", f), T);
    WARN("arm at " << (f == 1 ? 120 : 135) << " degrees: RMS / diagonal context " << context << ", poisson " << poisson);
    CHECK(context < 2e-3);
    CHECK(poisson > 10 * context);
  }
}
