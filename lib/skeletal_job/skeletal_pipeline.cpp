// The skeletal pipeline (skeletal_pipeline.hpp).
#include "skeletal_job/skeletal_pipeline.hpp"

#include <chrono>
#include <memory>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "core/stopwatch.hpp"
#include "mesh/write_mesh.hpp"
#include "skeletal_job/skeletal_methods.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "skeletal_job/skeletal_rig_inputs.hpp"
#include "rig/rig_pose.hpp"
#include "skinning/deformation_quality.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"

namespace deform {
namespace {

/// The pose of `frame` in the forms the methods take; warnings about normalised quaternions are
/// logged and returned.
SkeletalFramePose frame_pose(const Job& job, const SkeletalInputs& in, int frame, std::vector<std::string>& warnings) {
  SkeletalFramePose pose;
  if (in.rig) {  // a rig job: the animation's absolute transforms; relative rotations from them
    pose.transforms = rig_frame_transforms(in, frame);
    pose.relative_rotvecs = relative_rotation_vectors(*in.rig, pose.transforms);
    return pose;
  }
  BoneLocalTRS local;
  const auto relative = frame_rotations(job, in, frame, &warnings, &pose.relative_rotvecs, &local);
  for (const auto& w : warnings) log_warning(w);
  if (pose.relative_rotvecs.size() > 0) {
    pose.hints = unwrapped_rotation_vectors(in.skeleton, pose.relative_rotvecs);
  } else {
    pose.relative_rotvecs.resize(static_cast<Eigen::Index>(relative.size()), 3);
    for (size_t b = 0; b < relative.size(); ++b)
      pose.relative_rotvecs.row(static_cast<Eigen::Index>(b)) = rotation_vector_from_quaternion(relative[b]).transpose();
  }
  // Keys with translations or scales pose beyond rotation; without, this is the rotation-only FK.
  pose.transforms = forward_kinematics(in.skeleton, relative, local);
  return pose;
}

/// One frame: pose, the method's solve, the mesh written (and kept in `meshes` if non-null, for the
/// .glb); its report entry.
nlohmann::json solve_skeletal_frame(const Job& job, const SkeletalPrecompute& pre, const SkeletalMethod& method, int frame,
                                    const QualityReference& quality, FrameMeshes* meshes) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_ms();
  std::vector<std::string> warnings;
  const SkeletalFramePose pose = frame_pose(job, pre.in, frame, warnings);
  nlohmann::json r;
  const Eigen::MatrixXd X = method.solve(pose, r);
  if (!X.allFinite()) throw RuntimeFailure("frame " + std::to_string(frame) + ": the solve produced non-finite positions");
  r["solve_ms"] = ms_since(t0);
  r["solve_thread_cpu_ms"] = thread_cpu_ms() - cpu0;
  // The frame's quality against the rest (deformation_quality.hpp): one pass over faces and vertices.
  const auto tq = std::chrono::steady_clock::now();
  const DeformationQuality q = quality.measure(X);
  r["quality"] = {{"volume_ratio", q.volume_ratio}, {"min_edge_ratio", q.min_edge_ratio},
                  {"max_edge_ratio", q.max_edge_ratio}, {"inverted_faces", q.inverted_faces}};
  r["quality_ms"] = ms_since(tq);
  const auto t1 = std::chrono::steady_clock::now();
  write_mesh(expand_frame_pattern(job.output.mesh, frame), X, pre.in.rest.F, nullptr, job.output.normals);
  r["write_ms"] = ms_since(t1);
  if (meshes) meshes->add(frame, X, pre.in.rest.F);
  if (!warnings.empty()) r["warnings"] = warnings;
  return r;
}

}  // namespace

PreparedJob prepare_skeletal(const Job& job, StageCache& cache, Stage last) {
  std::shared_ptr<SkeletalMethod> method = make_skeletal_method(job);
  auto pre = std::make_shared<SkeletalPrecompute>(skeletal_precompute(job, cache));
  const SkeletalJob& s = job.skeletal;
  const auto t0 = std::chrono::steady_clock::now();
  PreparedJob out;
  nlohmann::json method_summary;
  method->prepare(*pre, cache, last, method_summary);
  out.summary["vertices"] = pre->in.rest.V.rows();
  out.summary["faces"] = pre->in.rest.F.rows();
  out.summary["bones"] = pre->in.skeleton.bone_count();
  out.summary["root_bone"] = pre->root_bone;
  out.summary["pin"] = s.pin;
  out.summary["method"] = s.method;
  out.summary["cutoff"] = s.cutoff;
  out.summary["precompute_ms"] = pre->precompute_ms + ms_since(t0);
  for (auto it = method_summary.begin(); it != method_summary.end(); ++it) out.summary[it.key()] = it.value();
  out.summary["bones_without_handle"] = pre->fields->bones_without_handle;
  if (pre->in.rig) {
    out.summary["rig"] = {{"file", s.rig}, {"weights", s.weights}, {"fps", pre->in.rig_fps}, {"frames", pre->in.rig_frames},
                          {"animation", pre->in.rig->animations[static_cast<size_t>(pre->in.rig_animation)].name},
                          {"parts", pre->in.rig->part_names}, {"attached_parts", pre->in.rig_attached_parts},
                          {"unweighted_bones", pre->in.rig->unweighted_bones}, {"warnings", pre->in.rig->warnings}};
    for (const auto& w : pre->in.rig->warnings) log_warning(s.rig + ": " + w);
  }
  if (!pre->fields->bones_without_handle.empty())
    log_info("note: " + std::to_string(pre->fields->bones_without_handle.size()) +
             " bones have no handle and get zero influence (listed in the report)");
  if (last != Stage::kSolve) return out;
  const Job* jp = &job;
  if (!job.output.gltf.empty()) out.meshes = std::make_shared<FrameMeshes>();
  FrameMeshes* meshes = out.meshes.get();
  auto quality = std::make_shared<const QualityReference>(pre->in.rest.V, pre->in.rest.F);
  out.solve_frame = [pre, method, jp, meshes, quality](int frame) {
    return solve_skeletal_frame(*jp, *pre, *method, frame, *quality, meshes);
  };
  return out;
}

}  // namespace deform
