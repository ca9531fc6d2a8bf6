#pragma once
// Skeletal methods as units behind one interface (thesis chapter 2): each method builds what it
// needs on top of the shared precompute (skeletal_precompute.hpp) and solves one frame. The
// registry refuses a name it does not know, so a new method is one new entry.
#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/prepared_job.hpp"
#include "pipeline/skeletal_precompute.hpp"
#include "skinning/skeleton.hpp"

namespace deform {

/// One frame's pose in the forms the methods need.
struct SkeletalFramePose {
  BoneTransforms transforms;            ///< #B absolute bone transforms (forward kinematics)
  std::vector<Eigen::Vector3d> hints;   ///< #B unwrapped branch hints (rotation-vector poses), else empty
  Eigen::MatrixXd relative_rotvecs;     ///< #B by 3 relative rotation vectors (radians; unwrapped for keys)
};

/// A prepared method: its per-frame solve and the figures its precompute adds to the summary.
struct SkeletalMethodUnit {
  /// #V by 3 positions of one frame; may add figures (residual, anchor error) to `report`.
  std::function<Eigen::MatrixXd(const SkeletalFramePose& pose, nlohmann::json& report)> solve;
  nlohmann::json summary;  ///< precompute figures of this method (factor size, anchors, ...)
};

/// A registry entry: the name a job gives in "method" and how to prepare it up to `last`.
struct SkeletalMethod {
  const char* name;
  const char* description;
  /// @param pre    shared precompute (inputs, fields, root bone)
  /// @param cache  stage cache for the method's own stages
  /// @param last   the last stage to run; a unit prepared for kPrecompute / kAnchors has no solve
  std::function<SkeletalMethodUnit(const Job& job, const SkeletalPrecompute& pre, StageCache& cache, Stage last)> prepare;
};

/// Every skeletal method, in registry order (poisson, lbs, dqs, context).
const std::vector<SkeletalMethod>& skeletal_methods();

/// The method named `name`. @throws JobError at /method for an unknown name (listing the known ones)
const SkeletalMethod& find_skeletal_method(const Job& job, const std::string& name);

/// The context method's unit (skeletal_context.cpp), registered under "context".
SkeletalMethodUnit prepare_context_method(const Job& job, const SkeletalPrecompute& pre, StageCache& cache, Stage last);

}  // namespace deform
