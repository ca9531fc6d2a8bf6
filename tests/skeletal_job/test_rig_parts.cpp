// Characters of several meshes and parts (issue 16) through every skeletal method: BCN_Epileptic.X
// (54 bones, 3 meshes) of Debian's assimp-testmodels, whose parts hold no vertex of the root bone's
// handle. The Poisson stitch pins each such part by its own dominant bone's handle (stitch_pins):
// every method runs, every frame is finite, and a part that no bone's handle touched moves rigidly
// with its bone, as LBS moves it. Skips, saying so, when assimp-testmodels is not installed.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "job/job.hpp"
#include "mesh/mesh_io.hpp"
#include "rig/rig_pose.hpp"
#include "skeletal_job/skeletal_pipeline.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "skeletal_job/skeletal_rig_inputs.hpp"
#include "skinning/mesh_components.hpp"
#include "support/scratch.hpp"

using namespace deform;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kBcn = "/usr/share/assimp/models/X/BCN_Epileptic.X";

json bcn_job(const fs::path& dir, const std::string& method, const std::string& weights) {
  return json{{"kind", "skeletal"}, {"rig", kBcn}, {"method", method}, {"weights", weights},
              {"output", {{"mesh", (dir / (method + "-" + weights + ".####.obj")).string()},
                          {"report", (dir / (method + ".json")).string()}}}};
}

Job parsed(const json& j, const fs::path& dir) { return parse_job(j.dump(), (dir / "job.json").string(), dir.string()); }

/// Run `frames` of `j` through the library pipeline; each frame's mesh read back and required finite.
std::vector<Eigen::MatrixXd> run_frames(const json& j, const fs::path& dir, const std::vector<int>& frames,
                                        std::vector<json>* reports = nullptr) {
  const Job job = parsed(j, dir);
  StageCache cache("");
  const PreparedJob p = prepare_skeletal(job, cache, Stage::kSolve);
  std::vector<Eigen::MatrixXd> X;
  for (int f : frames) {
    const json r = p.solve_frame(f);
    if (reports) reports->push_back(r);
    char name[16];
    std::snprintf(name, sizeof name, "%04d", f);
    std::string path = j["output"]["mesh"].get<std::string>();
    path.replace(path.find("####"), 4, name);
    X.push_back(read_mesh(path).V);
    INFO(j["method"] << " frame " << f);
    CHECK(X.back().allFinite());
  }
  return X;
}

/// Four frames spread over the animation, first and last included.
std::vector<int> spread_frames(const SkeletalInputs& in) {
  const std::vector<int> all = rig_job_frames(in);
  const size_t n = all.size();
  return {all.front(), all[n / 3], all[2 * n / 3], all.back()};
}

}  // namespace

TEST_CASE("rig parts: BCN_Epileptic.X runs with poisson, lbs, dqs and context, every frame finite with its quality") {
  if (!fs::is_regular_file(kBcn)) {
    WARN("SKIPPED: " << kBcn << " missing (Debian package assimp-testmodels)");
    return;
  }
  const deform_test::ScratchDir dir("rig-parts-bcn");
  StageCache none("");
  const SkeletalPrecompute pre = skeletal_precompute(parsed(bcn_job(dir, "lbs", "asset"), dir), none);
  const std::vector<int> frames = spread_frames(pre.in);
  // The context example: LBS's output of a mid frame, with that frame's relative rotations (degrees).
  const int k = frames[1];
  run_frames(bcn_job(dir, "lbs", "asset"), dir, {k});
  const Eigen::MatrixXd rotvecs = relative_rotation_vectors(*pre.in.rig, rig_frame_transforms(pre.in, k)) * (180.0 / M_PI);
  json pose = json::array();
  for (Eigen::Index b = 0; b < rotvecs.rows(); ++b) pose.push_back({rotvecs(b, 0), rotvecs(b, 1), rotvecs(b, 2)});
  char example[16];
  std::snprintf(example, sizeof example, "%04d", k);
  fs::copy_file(dir / ("lbs-asset." + std::string(example) + ".obj"), dir / "example.obj");
  for (const char* method : {"poisson", "lbs", "dqs", "context"}) {
    DYNAMIC_SECTION(method) {
      json j = bcn_job(dir, method, "asset");
      if (std::string(method) == "context") {
        j["examples"] = json::array({{{"mesh", (dir / "example.obj").string()}, {"pose", pose}}});
        j.erase("weights");  // context blends the harmonic fields' rotations (weights: asset is lbs, dqs, poisson)
      }
      std::vector<json> reports;
      const auto X = run_frames(j, dir, frames, &reports);
      REQUIRE(reports.size() == frames.size());
      for (const json& r : reports) {
        INFO(r.dump());
        REQUIRE(r.contains("quality"));
        const json& q = r["quality"];
        CHECK(std::isfinite(q["volume_ratio"].get<double>()));
        CHECK(q["volume_ratio"].get<double>() > 0.5);
        CHECK(q["min_edge_ratio"].get<double>() > 0);
        CHECK(q["min_edge_ratio"].get<double>() <= q["max_edge_ratio"].get<double>());
        CHECK(q["inverted_faces"].get<long>() >= 0);
      }
    }
  }
}

// The attached part (a component without any handle vertex, made a handle of its dominant bone b by
// attach_unhandled_components) holds no root-handle vertex, so the stitch pins it by b. With the
// harmonic fields its vertices all have weight 1 for b: its faces blend R_b alone, the stitched part
// is T_b x up to the direct solve's rounding, and LBS puts it at T_b x exactly. Tolerance 1e-9 of the
// character's size: a consistent system solved by a factorization (relative residual ~1e-13 here).
TEST_CASE("rig parts: a part no bone's handle touched moves rigidly with its bone under poisson, as under lbs") {
  if (!fs::is_regular_file(kBcn)) {
    WARN("SKIPPED: " << kBcn << " missing (Debian package assimp-testmodels)");
    return;
  }
  const deform_test::ScratchDir dir("rig-parts-drift");
  StageCache none("");
  const SkeletalPrecompute pre = skeletal_precompute(parsed(bcn_job(dir, "poisson", "harmonic"), dir), none);
  REQUIRE(pre.in.rig_attached_parts >= 1);
  const ComponentTable parts = component_table(pre.in.rest.F, static_cast<int>(pre.in.rest.V.rows()));
  // The attached part: every vertex a handle of one bone that is not the root.
  int part = -1, bone = -1;
  for (int c = 0; c < parts.count() && part < 0; ++c) {
    int b = -2;
    bool one = true;
    for (int v = 0; v < parts.id.size(); ++v)
      if (parts.id(v) == c) {
        if (b == -2) b = pre.in.handles(v);
        one = one && pre.in.handles(v) == b && b >= 0;
      }
    if (one && b != pre.root_bone) part = c, bone = b;
  }
  REQUIRE(part >= 0);
  const std::vector<int> frames = spread_frames(pre.in);
  const auto P = run_frames(bcn_job(dir, "poisson", "harmonic"), dir, frames);
  const auto L = run_frames(bcn_job(dir, "lbs", "harmonic"), dir, frames);
  const Eigen::MatrixXd& R = pre.in.rest.V;
  const double size = (R.colwise().maxCoeff() - R.colwise().minCoeff()).norm();
  double most = 0;  // the part does move: the test is not of a part at rest
  for (size_t i = 0; i < frames.size(); ++i) {
    const Eigen::Affine3d T = rig_frame_transforms(pre.in, frames[i])[static_cast<size_t>(bone)];
    double to_bone = 0, to_lbs = 0, moved = 0;
    for (int v = 0; v < parts.id.size(); ++v) {
      if (parts.id(v) != part) continue;
      const Eigen::RowVector3d rigid = (T * Eigen::Vector3d(R.row(v))).transpose();
      to_bone = std::max(to_bone, (P[i].row(v) - rigid).norm());
      to_lbs = std::max(to_lbs, (P[i].row(v) - L[i].row(v)).norm());
      moved = std::max(moved, (rigid - R.row(v)).norm());
    }
    INFO("frame " << frames[i] << ", part of bone " << bone << ": moved " << moved << ", size " << size);
    CHECK(to_bone <= 1e-9 * size);
    CHECK(to_lbs <= 1e-9 * size);
    most = std::max(most, moved);
  }
  CHECK(most > 0.01 * size);
}

// pin all-handles on a multi-part rig (thesis 2.7): every handle vertex of every part, the root's and
// the parts' own bones' alike, lands on its bone's rigid image in every frame (the transforms
// computed here from the rig, independent of the stitch's pins), where part pins hold only each
// part's dominant bone.
TEST_CASE("rig parts: with pin all-handles every handle vertex of every part follows its own bone") {
  if (!fs::is_regular_file(kBcn)) {
    WARN("SKIPPED: " << kBcn << " missing (Debian package assimp-testmodels)");
    return;
  }
  const deform_test::ScratchDir dir("rig-parts-all-handles");
  json j = bcn_job(dir, "poisson", "harmonic");
  j["pin"] = "all-handles";
  StageCache none("");
  const SkeletalPrecompute pre = skeletal_precompute(parsed(j, dir), none);
  REQUIRE(pre.options.all_handles);
  const std::vector<int> frames = spread_frames(pre.in);
  const auto X = run_frames(j, dir, frames);
  const auto P = run_frames(bcn_job(dir, "poisson", "harmonic"), dir, frames);
  const Eigen::MatrixXd& R = pre.in.rest.V;
  const double size = (R.colwise().maxCoeff() - R.colwise().minCoeff()).norm();
  double part_pins_gap = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const BoneTransforms T = rig_frame_transforms(pre.in, frames[i]);
    double gap = 0;
    for (int v = 0; v < R.rows(); ++v) {
      const int b = pre.in.handles(v);
      if (b < 0) continue;
      const Eigen::RowVector3d rigid = (T[static_cast<size_t>(b)] * Eigen::Vector3d(R.row(v))).transpose();
      gap = std::max(gap, (X[i].row(v) - rigid).norm());
      part_pins_gap = std::max(part_pins_gap, (P[i].row(v) - rigid).norm());
    }
    INFO("frame " << frames[i]);
    CHECK(gap <= 1e-9 * size);
  }
  // Part pins leave the other bones' handle vertices to the gradients: they do not all land.
  CHECK(part_pins_gap > 1e-6 * size);
}
