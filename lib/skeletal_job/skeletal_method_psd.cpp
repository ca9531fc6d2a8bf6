// The psd baseline (thesis Fig. 2.5c, [LCF00]): displacement pose-space deformation with the context
// method's examples and WPSD weights. Each example becomes a per-vertex displacement in the rest
// frame (the inverse of its own pose's blended LBS transform applied to it); per frame the WPSD
// weights of every vertex blend them, and LBS with the untruncated harmonic weights (the lbs
// method's) poses rest + displacement. No Poisson factor and no anchors: beside `context` on the
// same examples it shows what stitching blended gradients adds over blending vertex offsets.
#include <memory>

#include "skeletal_job/context_examples.hpp"
#include "skeletal_job/skeletal_method.hpp"
#include "skinning/pose_space_displacement.hpp"
#include "skinning/sparse_weights.hpp"
#include "skinning/wpsd.hpp"

namespace deform {
namespace {

struct PsdRuntime {
  std::shared_ptr<const SparseWeights> weights;  // #V rows, untruncated harmonic (or asset) weights
  const Eigen::MatrixXd* rest = nullptr;         // the precompute's rest positions (outlive the method)
  std::vector<Eigen::MatrixXd> displacements;    // D, #V by 3 each, in job order
  WpsdModel wpsd;                                // one row per vertex
};

class PsdMethod : public SkeletalMethod {
 public:
  explicit PsdMethod(SkeletalMethodFields& f) : spec_(read_example_spec(f.top, *f.job, "psd")) {}

  SkeletalSystem system() const override { return SkeletalSystem::kInfluenceFields; }

  std::vector<std::string> input_files() const override { return example_input_files(spec_); }

  /// The examples as prepare reads them (vertex count, faces, poses), so a bad one fails here.
  void validate(const SkeletalInputs& in, nlohmann::json& figures) const override {
    figures["examples"] = load_context_examples(spec_, in).size();
  }

  void prepare(const SkeletalPrecompute& pre, StageCache&, Stage last, nlohmann::json& summary) override {
    const std::vector<LoadedExample> loaded = load_context_examples(spec_, pre.in);
    summary["examples"] = loaded.size();
    if (last == Stage::kPrecompute) return;
    rt_->weights = std::make_shared<const SparseWeights>(truncate_weights(pre.fields->W, 1.0));
    rt_->rest = &pre.in.rest.V;
    const int bones = pre.in.skeleton.bone_count();
    Eigen::MatrixXd poses(static_cast<Eigen::Index>(loaded.size()), 3 * bones);
    rt_->displacements.clear();
    for (size_t k = 0; k < loaded.size(); ++k) {
      const BoneTransforms T = forward_kinematics(pre.in.skeleton, loaded[k].quats);
      rt_->displacements.push_back(rest_frame_displacement(pre.in.rest.V, *rt_->weights, T, loaded[k].V,
                                                           spec_.examples[k].mesh, example_path(spec_, k, "mesh")));
      poses.row(static_cast<Eigen::Index>(k)) = pose_row(loaded[k].rotvecs);
    }
    rt_->wpsd = vertex_wpsd_model(pre.fields->W, pre.in.skeleton.bone_parent, poses);
  }

  Eigen::MatrixXd solve(const SkeletalFramePose& pose, nlohmann::json&) const override {
    const Eigen::MatrixXd d = blend_displacements(wpsd_weights(rt_->wpsd, pose.relative_rotvecs), rt_->displacements);
    return pose_space_displacement(*rt_->rest, d, *rt_->weights, pose.transforms);
  }

 private:
  ContextSpec spec_;  // examples only (read_example_spec)
  std::shared_ptr<PsdRuntime> rt_ = std::make_shared<PsdRuntime>();
};

}  // namespace

std::unique_ptr<SkeletalMethod> make_psd_method(SkeletalMethodFields& fields) { return std::make_unique<PsdMethod>(fields); }

}  // namespace deform
