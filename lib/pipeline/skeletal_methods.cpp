// The skeletal method registry: Poisson stitching of blended rotations (thesis 2.3.2), the LBS and
// DQS baselines on the same harmonic weights, and the context method (2.3.3-2.4, skeletal_context.cpp).
#include <memory>

#include "core/error.hpp"
#include "pipeline/skeletal_method.hpp"
#include "pipeline/skeletal_poisson_rig.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/skeletal_deformer.hpp"

namespace deform {
namespace {

SkeletalMethodUnit prepare_poisson(const Job&, const SkeletalPrecompute& pre, StageCache& cache, Stage) {
  const std::shared_ptr<const SkeletalDeformer> rig = skeletal_poisson_rig(pre, cache);
  SkeletalMethodUnit unit;
  unit.summary["factor_nonzeros"] = rig->stitcher().factor_nonzeros();
  unit.solve = [rig](const SkeletalFramePose& pose, nlohmann::json& report) {
    PoissonStats stats;
    // Rotation-vector poses carry their winding: blending then tells a 360-degree turn from none.
    Eigen::MatrixXd X = rig->pose(pose.transforms, &stats, pose.hints.empty() ? nullptr : &pose.hints);
    report["relative_residual"] = stats.relative_residual;
    return X;
  };
  return unit;
}

/// LBS and DQS use the untruncated vertex weights only: no Poisson factor, no face fields.
SkeletalMethodUnit prepare_blend(const SkeletalPrecompute& pre, bool dual_quaternion) {
  auto weights = std::make_shared<const SparseWeights>(truncate_weights(pre.fields->W, 1.0));
  const Eigen::MatrixXd* V = &pre.in.rest.V;
  SkeletalMethodUnit unit;
  unit.solve = [weights, V, dual_quaternion](const SkeletalFramePose& pose, nlohmann::json&) {
    return dual_quaternion ? dual_quaternion_skinning(*V, *weights, pose.transforms)
                           : linear_blend_skinning(*V, *weights, pose.transforms);
  };
  return unit;
}

}  // namespace

const std::vector<SkeletalMethod>& skeletal_methods() {
  static const std::vector<SkeletalMethod> methods = {
      {"poisson", "Poisson stitching of log-quaternion-blended face rotations (2.3.2)", prepare_poisson},
      {"lbs", "linear blend skinning with the harmonic weights (baseline)",
       [](const Job&, const SkeletalPrecompute& pre, StageCache&, Stage) { return prepare_blend(pre, false); }},
      {"dqs", "dual quaternion skinning with the harmonic weights (baseline)",
       [](const Job&, const SkeletalPrecompute& pre, StageCache&, Stage) { return prepare_blend(pre, true); }},
      {"context", "examples blended by WPSD at anchor faces, then Poisson stitching (2.3.3-2.5)", prepare_context_method},
  };
  return methods;
}

const SkeletalMethod& find_skeletal_method(const Job& job, const std::string& name) {
  std::string known;
  for (const SkeletalMethod& m : skeletal_methods()) {
    if (name == m.name) return m;
    known += (known.empty() ? "" : ", ") + std::string(m.name);
  }
  throw JobError(job.file, "/method", "unknown skeletal method '" + name + "' (known: " + known + ")");
}

}  // namespace deform
