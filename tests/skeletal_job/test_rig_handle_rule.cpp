// The handle rule of rig jobs without a `handles` field (handles_from_weights): a vertex is a handle
// of the bone with its largest weight when that weight is within 0.9 of the bone's own peak. Closed
// cases on small weight tables, then Debian's smooth-skinned animation_with_skeleton.fbx, whose
// weights never reach 0.9: an absolute threshold gave no bone a handle there and made the character
// one rigid handle; the rule gives 12 of its 14 bones a handle and the harmonic LBS follows the file's
// own skinning. Skips the asset part, saying so, when assimp-testmodels is not installed.
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "job/job.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "skeletal_job/skeletal_rig_inputs.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/sparse_weights.hpp"
#include "rig/rig_pose.hpp"
#include "support/scratch.hpp"

using namespace deform;
namespace fs = std::filesystem;

namespace {
Eigen::SparseMatrix<double, Eigen::RowMajor> table(const std::vector<std::vector<double>>& rows) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> W(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  std::vector<Eigen::Triplet<double>> t;
  for (size_t v = 0; v < rows.size(); ++v)
    for (size_t b = 0; b < rows[v].size(); ++b)
      if (rows[v][b] != 0) t.emplace_back(static_cast<int>(v), static_cast<int>(b), rows[v][b]);
  W.setFromTriplets(t.begin(), t.end());
  return W;
}
}  // namespace

TEST_CASE("rig handle rule: the largest weight on a vertex, within 0.9 of its bone's peak") {
  // bone 0 rigidly skinned (peak 1), bone 1 smooth (peak 0.6), bone 2 nowhere the largest (peak 0.4),
  // bone 3 unweighted.
  const auto W = table({{1.0, 0, 0, 0},       // bone 0 at its peak
                        {0.91, 0.09, 0, 0},   // bone 0, above 0.9 x 1
                        {0.85, 0.15, 0, 0},   // bone 0 below 0.9: free
                        {0.4, 0.6, 0, 0},     // bone 1 at its peak
                        {0.46, 0.54, 0, 0},   // bone 1 at exactly 0.9 x 0.6
                        {0.47, 0.53, 0, 0},   // bone 1 just below: free
                        {0.3, 0.3, 0.4, 0},   // bone 2 largest here but only 0.4 = its peak: a handle of 2
                        {0.35, 0.35, 0.3, 0}, // a tie of bones 0 and 1 (0.35 < 0.9 x 1 for bone 0): free
                        {0.45, 0.55, 0, 0}}); // bone 1 above 0.54
  const Eigen::VectorXi h = handles_from_weights(W, 0.9);
  const std::vector<int> expect = {0, 0, -1, 1, 1, -1, 2, -1, 1};
  for (size_t v = 0; v < expect.size(); ++v) {
    INFO("vertex " << v);
    CHECK(h(static_cast<Eigen::Index>(v)) == expect[v]);
  }
  // fraction 1: only each bone's peak vertices
  const Eigen::VectorXi p = handles_from_weights(table({{0.5, 0.5}, {0.2, 0.8}, {0.8, 0.2}}), 1.0);
  CHECK(p(0) == -1);  // bone 0's peak is 0.8
  CHECK(p(1) == 1);
  CHECK(p(2) == 0);
  // a tie goes to the lowest bone: bone 0 (peak 0.6) takes vertex 0 at 0.5 >= 0.8 x 0.6; bone 1
  // (peak 0.5) would have taken it too
  const Eigen::VectorXi t = handles_from_weights(table({{0.5, 0.5}, {0.6, 0.4}}), 0.8);
  CHECK(t(0) == 0);
  CHECK(t(1) == 0);
}

TEST_CASE("rig handle rule on a smooth-skinned character: every dominating bone gets a handle, none is attached whole") {
  const std::string kFbx = "/usr/share/assimp/models/FBX/animation_with_skeleton.fbx";
  if (!fs::is_regular_file(kFbx)) {
    WARN("SKIPPED: " << kFbx << " missing (Debian package assimp-testmodels)");
    return;
  }
  const deform_test::ScratchDir dir("rig-handle-rule");
  const nlohmann::json j = {{"kind", "skeletal"}, {"rig", kFbx}, {"method", "lbs"},
                            {"output", {{"mesh", (dir / "m.####.obj").string()}}}};
  const Job job = parse_job(j.dump(), (dir / "job.json").string(), dir.string());
  StageCache none("");
  const SkeletalPrecompute pre = skeletal_precompute(job, none);
  const int bones = pre.in.skeleton.bone_count();
  REQUIRE(bones == 14);
  int with_handle = 0;
  for (int b = 0; b < bones; ++b) with_handle += (pre.in.handles.array() == b).any() ? 1 : 0;
  CHECK(with_handle == 12);  // bone 1 has no weight, bone 2 is nowhere the largest (peak 0.3)
  CHECK(pre.in.rig_attached_parts == 0);
  // The harmonic fields from these handles, against the file's own skinning (LBS of its weights, the
  // Blender-checked deformation) at the last frame, measured against the animation's own motion from
  // its first frame; beside it, the old outcome: the whole character rigid with its dominant bone.
  const std::vector<int> frames = rig_job_frames(pre.in);
  const std::vector<Eigen::Affine3d> T0 = rig_frame_transforms(pre.in, frames.front()),
                                     T = rig_frame_transforms(pre.in, frames.back());
  const Eigen::MatrixXd& V = pre.in.rest.V;
  const Eigen::MatrixXd Wa = Eigen::MatrixXd(pre.in.rig->weights);
  const SparseWeights asset_w = truncate_weights(Wa, 1.0);
  const Eigen::MatrixXd asset = linear_blend_skinning(V, asset_w, T);
  const Eigen::MatrixXd harmonic = linear_blend_skinning(V, truncate_weights(pre.fields->W, 1.0), T);
  Eigen::Index dominant = 0;
  Wa.colwise().sum().maxCoeff(&dominant);
  Eigen::MatrixXd one = Eigen::MatrixXd::Zero(Wa.rows(), Wa.cols());
  one.col(dominant).setOnes();
  const Eigen::MatrixXd rigid = linear_blend_skinning(V, truncate_weights(one, 1.0), T);
  const auto rms = [](const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
    return std::sqrt((A - B).rowwise().squaredNorm().mean());
  };
  const double motion = rms(asset, linear_blend_skinning(V, asset_w, T0));
  INFO("rms to the file's skinning: harmonic " << rms(harmonic, asset) << ", one rigid bone " << rms(rigid, asset)
                                               << "; the animation moves it by " << motion);
  CHECK(motion > 0);
  CHECK(rms(harmonic, asset) < 0.6 * motion);
  CHECK(rms(rigid, asset) > 5 * motion);
}
