// The skeletal pipeline (thesis section 2.3.2): precompute harmonic influence fields (cached) and the
// factored Poisson system, then per frame forward kinematics, log-quaternion rotation blending and
// Poisson stitching (or the LBS / DQS baselines with the same weights).
#include <chrono>
#include <memory>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/obj_writer.hpp"
#include "pipeline/prepared_job.hpp"
#include "pipeline/skeletal_inputs.hpp"
#include "pipeline/skeletal_precompute.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/poisson_stitch.hpp"
#include "skinning/rotation_blend.hpp"

namespace deform {
namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

SkeletalPrecompute skeletal_precompute(const Job& job, StageCache& cache) {
  SkeletalPrecompute pre;
  pre.in = load_skeletal_inputs(job);
  const SkeletalJob& s = job.skeletal;
  const auto t0 = std::chrono::steady_clock::now();
  pre.L = cotangent_laplacian(pre.in.rest);
  // The fields depend on the mesh, the skeleton's bone count and the handles only.
  ContentHash key;
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pre.in.handles.data(), sizeof(int) * pre.in.handles.size());
  key.add(static_cast<int64_t>(pre.in.skeleton.bone_count()));
  const Blob blob = cache.get_or_compute("skeletal-fields", key, [&] {
    const InfluenceFields fields = influence_fields(pre.in.rest, pre.L, pre.in.handles, pre.in.skeleton.bone_count(),
                                                    s.handles.empty() ? job.file : s.handles);
    Blob b;
    b.put("W", fields.W);
    Eigen::MatrixXi none(static_cast<Eigen::Index>(fields.bones_without_handle.size()), 1);
    for (size_t i = 0; i < fields.bones_without_handle.size(); ++i) none(static_cast<Eigen::Index>(i)) = fields.bones_without_handle[i];
    b.put("bones_without_handle", none);
    return b;
  });
  pre.W = blob.get_d("W");
  const Eigen::MatrixXi none = blob.get_i("bones_without_handle");
  for (Eigen::Index i = 0; i < none.rows(); ++i) pre.bones_without_handle.push_back(none(i));
  pre.fields_ms = ms_since(t0);
  pre.face_weights = face_fields(pre.in.rest.F, pre.W, s.cutoff);
  // The LBS / DQS baselines use the untruncated vertex fields, as users know them.
  if (s.method == "lbs" || s.method == "dqs") pre.vertex_weights = truncate_weights(pre.W, 1.0);
  pre.root = s.root >= 0 ? s.root : default_root_bone(pre.in.skeleton.bone_parent, pre.in.handles);
  if (pre.root >= pre.in.skeleton.bone_count())
    throw JobError(job.file, "/root", "bone " + std::to_string(pre.root) + " does not exist; the skeleton has " +
                                          std::to_string(pre.in.skeleton.bone_count()) + " bones");
  pre.pins = handle_vertices(pre.in.handles, pre.root);
  if (pre.pins.empty()) throw JobError(job.file, "/root", "bone " + std::to_string(pre.root) + " has no handle vertices");
  return pre;
}

PreparedJob prepare_skeletal(const Job& job, StageCache& cache, Stage last) {
  auto pre = std::make_shared<SkeletalPrecompute>(skeletal_precompute(job, cache));
  const SkeletalJob& s = job.skeletal;
  PreparedJob out;
  out.summary["vertices"] = pre->in.rest.V.rows();
  out.summary["faces"] = pre->in.rest.F.rows();
  out.summary["bones"] = pre->in.skeleton.bone_count();
  out.summary["root_bone"] = pre->root;
  out.summary["pin"] = s.pin;
  out.summary["method"] = s.method;
  out.summary["cutoff"] = s.cutoff;
  out.summary["fields_ms"] = pre->fields_ms;
  out.summary["bones_without_handle"] = pre->bones_without_handle;
  if (!pre->bones_without_handle.empty())
    log_info("note: " + std::to_string(pre->bones_without_handle.size()) + " bones have no handle and get zero influence");
  std::shared_ptr<PoissonStitcher> stitcher;
  if (s.method == "poisson") {
    const auto t0 = std::chrono::steady_clock::now();
    stitcher = std::make_shared<PoissonStitcher>(pre->in.rest, pre->L, pre->pins,
                                                 s.pin == "root-handle" ? PinMode::kRootHandle : PinMode::kTranslation,
                                                 s.rest);
    out.summary["factor_ms"] = ms_since(t0);
    out.summary["factor_nonzeros"] = stitcher->factor_nonzeros();
  }
  if (last != Stage::kSolve) return out;
  const Job* jp = &job;
  out.solve_frame = [pre, stitcher, jp](int frame) {
    const Job& job = *jp;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> warnings;
    Eigen::MatrixXd rotvecs;
    const auto relative = frame_rotations(job, pre->in, frame, &warnings, &rotvecs);
    for (const auto& w : warnings) log_warning(w);
    const BoneTransforms T = forward_kinematics(pre->in.skeleton, relative);
    nlohmann::json r;
    Eigen::MatrixXd X;
    const std::string& method = job.skeletal.method;
    if (method == "poisson") {
      // Rotation-vector poses carry their winding: blending then tells a 360-degree turn from none.
      std::vector<Eigen::Vector3d> hints;
      if (rotvecs.size() > 0) hints = unwrapped_rotation_vectors(pre->in.skeleton, rotvecs);
      const auto R = blend_rotations(pre->face_weights, bone_rotations(T), hints.empty() ? nullptr : &hints);
      PoissonStats stats;
      X = stitcher->solve(R, stitcher->rigid_pin_targets(T[pre->root]), &stats);
      r["relative_residual"] = stats.relative_residual;
    } else if (method == "lbs") {
      X = linear_blend_skinning(pre->in.rest.V, pre->vertex_weights, T);
    } else {
      X = dual_quaternion_skinning(pre->in.rest.V, pre->vertex_weights, T);
    }
    if (!X.allFinite()) throw RuntimeFailure("frame " + std::to_string(frame) + ": the solve produced non-finite positions");
    r["solve_ms"] = ms_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    write_obj(expand_frame_pattern(job.output.mesh, frame), X, pre->in.rest.F);
    r["write_ms"] = ms_since(t1);
    if (!warnings.empty()) r["warnings"] = warnings;
    return r;
  };
  return out;
}

}  // namespace deform
