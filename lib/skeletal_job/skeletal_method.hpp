#pragma once
// A skeletal method as one unit (thesis chapter 2): its job fields, its checks, its stages on top of
// the shared precompute (skeletal_precompute.hpp) and its per-frame solve. The skeletal pipeline
// drives every method through this interface without knowing which it holds; skeletal_methods.cpp is
// the registry (one line per method), as planar_job/planar_methods.cpp is for the planar family.
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "job/job.hpp"
#include "job/json_reader.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "skinning/skeleton.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// The fields of a skeletal job left to its method: the job object with the common fields already
/// taken. A unit reads its own fields from `top`; make_skeletal_method then refuses every field
/// nobody read.
struct SkeletalMethodFields {
  const Job* job = nullptr;
  JsonObject top;
};

/// One frame's pose in the forms the methods need.
struct SkeletalFramePose {
  BoneTransforms transforms;            ///< #B absolute bone transforms (forward kinematics)
  std::vector<Eigen::Vector3d> hints;   ///< #B unwrapped branch hints (rotation-vector poses), else empty
  Eigen::MatrixXd relative_rotvecs;     ///< #B by 3 relative rotation vectors (radians; unwrapped for keys)
};

/// The linear system a method factors once per rest mesh: what `deform validate` estimates the
/// conditioning of.
enum class SkeletalSystem {
  kInfluenceFields,  ///< only the harmonic fields (eq. 2.1): L with every handle vertex Dirichlet
  kPoissonStitch,    ///< the Poisson stitch (eq. 2.3) with the job's pins (pin mode, root bone)
};

class SkeletalMethod {
 public:
  virtual ~SkeletalMethod() = default;

  /// The system the method factors (validate's conditioning estimate).
  virtual SkeletalSystem system() const = 0;

  /// Whether the method has an anchors stage between precompute and solve (its own cached data
  /// computed once per job, e.g. encoded examples): the farm plan then adds an anchors task.
  virtual bool has_anchors_stage() const { return false; }

  /// Input files the method's own fields name (absolute), so that no output may overwrite them.
  virtual std::vector<std::string> input_files() const { return {}; }

  /// Checks of the method's own inputs against the loaded rig, the same ones its stages make, so that
  /// `validate` exit 0 means `run` will not refuse them.
  /// @param in       the job's loaded inputs
  /// @param figures  receives the method's figures for the validate report (e.g. "examples")
  /// @throws JobError / InputError naming the file and the field
  virtual void validate(const SkeletalInputs& in, nlohmann::json& figures) const {
    (void)in;
    (void)figures;
  }

  /// Run the method's own stages on the shared precompute, up to `last` (a unit prepared for
  /// kPrecompute or kAnchors is not solved).
  /// @param pre      shared precompute (inputs, fields, root bone), kept alive by the caller while
  ///                 the method solves
  /// @param cache    stage cache for the method's own stages
  /// @param summary  receives the method's precompute figures (factor size, anchors, ...)
  virtual void prepare(const SkeletalPrecompute& pre, StageCache& cache, Stage last, nlohmann::json& summary) = 0;

  /// #V by 3 positions of one frame, after prepare(..., Stage::kSolve, ...). Thread-safe (frames run
  /// in parallel).
  /// @param report  receives the method's figures of the frame (solve residual, ...)
  virtual Eigen::MatrixXd solve(const SkeletalFramePose& pose, nlohmann::json& report) const = 0;

  /// `deform export anchors`: the method's anchors stage as JSON, for methods that have one
  /// (has_anchors_stage()); the default is never called.
  virtual void export_anchors(const SkeletalPrecompute& pre, StageCache& cache, const std::string& path) const;
};

}  // namespace deform
