// The lbs and dqs baselines: linear blend and dual quaternion skinning with the untruncated harmonic
// vertex weights of the precompute (eq. 2.1); no Poisson factor, no face fields.
#include <memory>

#include "skeletal_job/skeletal_method.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/skeleton.hpp"
#include "skinning/sparse_weights.hpp"

namespace deform {
namespace {

class BlendSkinningMethod : public SkeletalMethod {
 public:
  explicit BlendSkinningMethod(bool dual_quaternion) : dual_quaternion_(dual_quaternion) {}

  SkeletalSystem system() const override { return SkeletalSystem::kInfluenceFields; }

  void prepare(const SkeletalPrecompute& pre, StageCache&, Stage, nlohmann::json&) override {
    weights_ = std::make_shared<const SparseWeights>(truncate_weights(pre.fields->W, 1.0));
    rest_ = &pre.in.rest.V;
    pivots_ = bone_pivots(pre.in.skeleton);  // where a scaling bone's stretch is centred (dqs)
  }

  Eigen::MatrixXd solve(const SkeletalFramePose& pose, nlohmann::json&) const override {
    return dual_quaternion_ ? dual_quaternion_skinning(*rest_, *weights_, pose.transforms, &pivots_)
                            : linear_blend_skinning(*rest_, *weights_, pose.transforms);
  }

 private:
  bool dual_quaternion_;
  std::shared_ptr<const SparseWeights> weights_;
  const Eigen::MatrixXd* rest_ = nullptr;  // the precompute's rest positions, which outlive the method
  Eigen::MatrixXd pivots_;                 // #B by 3 rest source joints
};

}  // namespace

std::unique_ptr<SkeletalMethod> make_lbs_method(SkeletalMethodFields&) { return std::make_unique<BlendSkinningMethod>(false); }
std::unique_ptr<SkeletalMethod> make_dqs_method(SkeletalMethodFields&) { return std::make_unique<BlendSkinningMethod>(true); }

}  // namespace deform
