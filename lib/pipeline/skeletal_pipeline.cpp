// The skeletal pipeline (thesis section 2.3.2): precompute the rig once (harmonic influence fields
// cached), then per frame forward kinematics, log-quaternion rotation blending and Poisson stitching,
// or the LBS / DQS baselines with the same weights.
#include <chrono>
#include <optional>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "mesh/write_mesh.hpp"
#include "pipeline/prepared_job.hpp"
#include "pipeline/skeletal_precompute.hpp"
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
  // Progress lines while the rig is built (fields on a cache miss, the factorization always).
  const Heartbeat alive("skeletal precompute, " + std::to_string(pre.in.rest.V.rows()) + " vertices");
  SkinningOptions opt;
  opt.cutoff = s.cutoff;
  opt.pin = s.pin == "root-handle" ? PinMode::kRootHandle : PinMode::kTranslation;
  opt.root_bone = s.root;
  if (s.root >= pre.in.skeleton.bone_count())
    throw JobError(job.file, "/root", "bone " + std::to_string(s.root) + " does not exist; the skeleton has " +
                                          std::to_string(pre.in.skeleton.bone_count()) + " bones");
  // The fields depend on the mesh, the handles and the bone count only (content, not file names).
  ContentHash key;
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pre.in.handles.data(), sizeof(int) * pre.in.handles.size());
  key.add(static_cast<int64_t>(pre.in.skeleton.bone_count()));
  const std::string source = s.handles.empty() ? job.file : s.handles;
  std::optional<SkeletalDeformer> solved;
  // A loaded entry must hold one finite weight per vertex and bone (a wrong-sized W was refused as
  // bad input, an infinite one gave NaN frames): anything else is recomputed.
  const int64_t vertices = pre.in.rest.V.rows(), bones = pre.in.skeleton.bone_count();
  const Blob blob = cache.get_or_compute(
      kSkeletalFieldsStage, key,
      [&] {
        solved.emplace(pre.in.rest, pre.in.skeleton, pre.in.handles, opt, source);
        Blob b;
        b.put("W", solved->fields().W);
        return b;
      },
      [&](const Blob& b) { return b.mismatch<Eigen::MatrixXd>("W", vertices, bones); });
  pre.rig = solved ? std::make_shared<const SkeletalDeformer>(std::move(*solved))
                   : std::make_shared<const SkeletalDeformer>(pre.in.rest, pre.in.skeleton, pre.in.handles,
                                                              blob.get_d("W"), opt, source);
  pre.precompute_ms = ms_since(t0);
  return pre;
}

PreparedJob prepare_skeletal(const Job& job, StageCache& cache, Stage last) {
  auto pre = std::make_shared<SkeletalPrecompute>(skeletal_precompute(job, cache));
  const SkeletalDeformer& rig = *pre->rig;
  const SkeletalJob& s = job.skeletal;
  PreparedJob out;
  out.summary["vertices"] = rig.rest().V.rows();
  out.summary["faces"] = rig.rest().F.rows();
  out.summary["bones"] = rig.skeleton().bone_count();
  out.summary["root_bone"] = rig.root_bone();
  out.summary["pin"] = s.pin;
  out.summary["method"] = s.method;
  out.summary["cutoff"] = s.cutoff;
  out.summary["precompute_ms"] = pre->precompute_ms;
  out.summary["factor_nonzeros"] = rig.stitcher().factor_nonzeros();
  out.summary["bones_without_handle"] = rig.fields().bones_without_handle;
  if (!rig.fields().bones_without_handle.empty())
    log_info("note: " + std::to_string(rig.fields().bones_without_handle.size()) +
             " bones have no handle and get zero influence (listed in the report)");
  if (last != Stage::kSolve) return out;
  const Job* jp = &job;
  out.solve_frame = [pre, jp](int frame) {
    const Job& job = *jp;
    const SkeletalDeformer& rig = *pre->rig;
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> warnings;
    Eigen::MatrixXd rotvecs;
    const auto relative = frame_rotations(job, pre->in, frame, &warnings, &rotvecs);
    for (const auto& w : warnings) log_warning(w);
    const BoneTransforms T = forward_kinematics(rig.skeleton(), relative);
    nlohmann::json r;
    Eigen::MatrixXd X;
    const std::string& method = job.skeletal.method;
    if (method == "poisson") {
      // Rotation-vector poses carry their winding: blending then tells a 360-degree turn from none.
      std::vector<Eigen::Vector3d> hints;
      if (rotvecs.size() > 0) hints = unwrapped_rotation_vectors(rig.skeleton(), rotvecs);
      PoissonStats stats;
      X = rig.pose(T, &stats, hints.empty() ? nullptr : &hints);
      r["relative_residual"] = stats.relative_residual;
    } else if (method == "lbs") {
      X = rig.linear_blend(T);
    } else {
      X = rig.dual_quaternion(T);
    }
    if (!X.allFinite()) throw RuntimeFailure("frame " + std::to_string(frame) + ": the solve produced non-finite positions");
    r["solve_ms"] = ms_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    write_mesh(expand_frame_pattern(job.output.mesh, frame), X, rig.rest().F);
    r["write_ms"] = ms_since(t1);
    if (!warnings.empty()) r["warnings"] = warnings;
    return r;
  };
  return out;
}

}  // namespace deform
