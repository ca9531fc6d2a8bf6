// The poisson method (thesis 2.3.2): per-face rotations blended in log-quaternion space relative to
// the face's dominant bone, stitched by the Poisson system of eq. 2.3 factored once (its factor is a
// stage-cache entry, skeletal_poisson_rig.hpp).
#include <memory>

#include "skeletal_job/skeletal_method.hpp"
#include "skeletal_job/skeletal_poisson_rig.hpp"

namespace deform {
namespace {

class PoissonMethod : public SkeletalMethod {
 public:
  SkeletalSystem system() const override { return SkeletalSystem::kPoissonStitch; }

  void prepare(const SkeletalPrecompute& pre, StageCache& cache, Stage, nlohmann::json& summary) override {
    rig_ = skeletal_poisson_rig(pre, cache);
    summary["factor_nonzeros"] = rig_->stitcher().factor_nonzeros();
    if (pre.options.part_pins) summary["part_pinned_components"] = rig_->pins().part_pinned;
  }

  Eigen::MatrixXd solve(const SkeletalFramePose& pose, nlohmann::json& report) const override {
    PoissonStats stats;
    // Rotation-vector poses carry their winding: blending then tells a 360-degree turn from none.
    Eigen::MatrixXd X = rig_->pose(pose.transforms, &stats, pose.hints.empty() ? nullptr : &pose.hints);
    report["relative_residual"] = stats.relative_residual;
    return X;
  }

 private:
  std::shared_ptr<const SkeletalDeformer> rig_;
};

}  // namespace

std::unique_ptr<SkeletalMethod> make_poisson_method(SkeletalMethodFields&) { return std::make_unique<PoissonMethod>(); }

}  // namespace deform
