// The skeletal pipeline (thesis chapter 2): the shared precompute (inputs, harmonic influence fields
// cached), then the job's method from the registry (skeletal_method.hpp) solves each frame after
// forward kinematics.
#include <chrono>
#include <ctime>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_pattern.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "mesh/write_mesh.hpp"
#include "pipeline/job_checks.hpp"
#include "pipeline/prepared_job.hpp"
#include "pipeline/skeletal_method.hpp"
#include "pipeline/skeletal_precompute.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"

namespace deform {
namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

/// CPU time of the calling thread, ms: with --threads 1 the whole solve runs here, and unlike wall
/// time it does not grow when other processes take the cores (benchmarks on a shared machine).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
}

InfluenceFields fields_from_cache(const Eigen::Map<const Eigen::MatrixXd>& W, const Eigen::VectorXi& handles, int bones) {
  InfluenceFields f;
  f.W = W;
  for (int b = 0; b < bones; ++b)
    if (!(handles.array() == b).any()) f.bones_without_handle.push_back(b);
  f.min_value = W.size() ? W.minCoeff() : 0;
  f.max_value = W.size() ? W.maxCoeff() : 0;
  return f;
}
}  // namespace

SkeletalPrecompute skeletal_precompute(const Job& job, StageCache& cache) {
  SkeletalPrecompute pre;
  pre.in = load_skeletal_inputs(job);
  check_skeletal_rig(job, pre.in);  // the checks validate shares (job_checks.hpp)
  const SkeletalJob& s = job.skeletal;
  const auto t0 = std::chrono::steady_clock::now();
  // Progress lines while the rig is built (fields on a cache miss, the factorization always).
  const Heartbeat alive("skeletal precompute, " + std::to_string(pre.in.rest.V.rows()) + " vertices");
  pre.options.cutoff = s.cutoff;
  pre.options.pin = s.pin == "root-handle" ? PinMode::kRootHandle : PinMode::kTranslation;
  pre.options.root_bone = s.root;
  const int bones = pre.in.skeleton.bone_count();
  if (s.root >= bones)
    throw JobError(job.file, "/root", "bone " + std::to_string(s.root) + " does not exist; the skeleton has " +
                                          std::to_string(bones) + " bones");
  pre.source = s.handles.empty() ? job.file : s.handles;
  // The fields depend on the mesh, the handles and the bone count only (content, not file names).
  ContentHash key;
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pre.in.handles.data(), sizeof(int) * pre.in.handles.size());
  key.add(static_cast<int64_t>(bones));
  bool solved = false;
  // A loaded entry must hold one finite weight per vertex and bone (a wrong-sized W was refused as
  // bad input, an infinite one gave NaN frames): anything else is recomputed.
  const int64_t vertices = pre.in.rest.V.rows();
  const Blob blob = cache.get_or_compute(
      kSkeletalFieldsStage, key,
      [&] {
        pre.fields = std::make_shared<const InfluenceFields>(influence_fields(
            pre.in.rest, cotangent_laplacian(pre.in.rest, pre.source), pre.in.handles, bones, pre.source));
        solved = true;
        Blob b;
        b.put("W", pre.fields->W);
        return b;
      },
      [&](const Blob& b) { return b.mismatch<Eigen::MatrixXd>("W", vertices, bones); });
  if (!solved) {
    // One copy, from the mapped entry into the fields that every rig then shares.
    const auto W = blob.view<Eigen::MatrixXd>("W");
    if (W.rows() != pre.in.rest.V.rows() || W.cols() != bones)
      throw InputError(pre.source, "cached influence fields are " + std::to_string(W.rows()) + " by " +
                                       std::to_string(W.cols()) + "; the rig needs " +
                                       std::to_string(pre.in.rest.V.rows()) + " by " + std::to_string(bones));
    pre.fields = std::make_shared<const InfluenceFields>(fields_from_cache(W, pre.in.handles, bones));
  }
  if (s.root >= 0) {
    if (!(pre.in.handles.array() == s.root).any())
      throw InputError(pre.source, "root bone " + std::to_string(s.root) + " has no handle vertex to pin");
    pre.root_bone = s.root;
  } else {
    pre.root_bone = default_root_bone(pre.in.skeleton.bone_parent, pre.in.handles);
  }
  pre.precompute_ms = ms_since(t0);
  return pre;
}

PreparedJob prepare_skeletal(const Job& job, StageCache& cache, Stage last) {
  const SkeletalMethod& method = find_skeletal_method(job, job.skeletal.method);
  auto pre = std::make_shared<SkeletalPrecompute>(skeletal_precompute(job, cache));
  const SkeletalJob& s = job.skeletal;
  const auto t0 = std::chrono::steady_clock::now();
  auto unit = std::make_shared<SkeletalMethodUnit>(method.prepare(job, *pre, cache, last));
  PreparedJob out;
  out.summary["vertices"] = pre->in.rest.V.rows();
  out.summary["faces"] = pre->in.rest.F.rows();
  out.summary["bones"] = pre->in.skeleton.bone_count();
  out.summary["root_bone"] = pre->root_bone;
  out.summary["pin"] = s.pin;
  out.summary["method"] = s.method;
  out.summary["cutoff"] = s.cutoff;
  out.summary["precompute_ms"] = pre->precompute_ms + ms_since(t0);
  for (auto it = unit->summary.begin(); it != unit->summary.end(); ++it) out.summary[it.key()] = it.value();
  out.summary["bones_without_handle"] = pre->fields->bones_without_handle;
  if (!pre->fields->bones_without_handle.empty())
    log_info("note: " + std::to_string(pre->fields->bones_without_handle.size()) +
             " bones have no handle and get zero influence (listed in the report)");
  if (last != Stage::kSolve) return out;
  const Job* jp = &job;
  out.solve_frame = [pre, unit, jp](int frame) {
    const Job& job = *jp;
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_ms();
    std::vector<std::string> warnings;
    SkeletalFramePose pose;
    const auto relative = frame_rotations(job, pre->in, frame, &warnings, &pose.relative_rotvecs);
    for (const auto& w : warnings) log_warning(w);
    if (pose.relative_rotvecs.size() > 0) {
      pose.hints = unwrapped_rotation_vectors(pre->in.skeleton, pose.relative_rotvecs);
    } else {
      pose.relative_rotvecs.resize(static_cast<Eigen::Index>(relative.size()), 3);
      for (size_t b = 0; b < relative.size(); ++b)
        pose.relative_rotvecs.row(static_cast<Eigen::Index>(b)) = rotation_vector_from_quaternion(relative[b]).transpose();
    }
    pose.transforms = forward_kinematics(pre->in.skeleton, relative);
    nlohmann::json r;
    const Eigen::MatrixXd X = unit->solve(pose, r);
    if (!X.allFinite()) throw RuntimeFailure("frame " + std::to_string(frame) + ": the solve produced non-finite positions");
    r["solve_ms"] = ms_since(t0);
    r["solve_thread_cpu_ms"] = thread_cpu_ms() - cpu0;
    const auto t1 = std::chrono::steady_clock::now();
    write_mesh(expand_frame_pattern(job.output.mesh, frame), X, pre->in.rest.F);
    r["write_ms"] = ms_since(t1);
    if (!warnings.empty()) r["warnings"] = warnings;
    return r;
  };
  return out;
}

}  // namespace deform
