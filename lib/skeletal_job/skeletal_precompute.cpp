// The skeletal precompute stage shared by every method (skeletal_precompute.hpp).
#include "skeletal_job/skeletal_precompute.hpp"

#include <chrono>

#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skeletal_job/skeletal_rig_checks.hpp"

namespace deform {
namespace {

InfluenceFields fields_from_cache(const Eigen::Map<const Eigen::MatrixXd>& W, const Eigen::VectorXi& handles, int bones) {
  InfluenceFields f;
  f.W = W;
  for (int b = 0; b < bones; ++b)
    if (!(handles.array() == b).any()) f.bones_without_handle.push_back(b);
  f.min_value = W.size() ? W.minCoeff() : 0;
  f.max_value = W.size() ? W.maxCoeff() : 0;
  return f;
}

/// The harmonic fields (eq. 2.1) from the stage cache, or solved and stored. They depend on the
/// mesh, the handles and the bone count only (content, not file names). A loaded entry must hold one
/// finite weight per vertex and bone (a wrong-sized W was refused as bad input, an infinite one gave
/// NaN frames): anything else is recomputed.
std::shared_ptr<const InfluenceFields> cached_fields(const SkeletalPrecompute& pre, StageCache& cache) {
  const int bones = pre.in.skeleton.bone_count();
  ContentHash key;
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pre.in.handles.data(), sizeof(int) * pre.in.handles.size());
  key.add(static_cast<int64_t>(bones));
  std::shared_ptr<const InfluenceFields> solved;
  const std::string inputs = "rest mesh of " + std::to_string(pre.in.rest.V.rows()) + " vertices and " +
                             std::to_string(pre.in.rest.F.rows()) + " faces, " + std::to_string(bones) + " bones";
  const Blob blob = cache.get_or_compute(
      kSkeletalFieldsStage, key, inputs,
      [&] {
        solved = std::make_shared<const InfluenceFields>(influence_fields(
            pre.in.rest, cotangent_laplacian(pre.in.rest, pre.source), pre.in.handles, bones, pre.source));
        Blob b;
        b.put("W", solved->W);
        return b;
      },
      [&](const Blob& b) { return b.mismatch<Eigen::MatrixXd>("W", pre.in.rest.V.rows(), bones); });
  if (solved) return solved;
  // One copy, from the mapped entry into the fields that every rig then shares.
  return std::make_shared<const InfluenceFields>(fields_from_cache(blob.view<Eigen::MatrixXd>("W"), pre.in.handles, bones));
}

}  // namespace

SkeletalPrecompute skeletal_precompute(const Job& job, StageCache& cache) {
  SkeletalPrecompute pre;
  pre.in = load_skeletal_inputs(job);
  // The checks validate shares: root bone in range with a handle, every component reached and pinned.
  pre.root_bone = check_skeletal_rig(job, pre.in);
  const SkeletalJob& s = job.skeletal;
  const auto t0 = std::chrono::steady_clock::now();
  // Progress lines while the rig is built (fields on a cache miss, the factorization always).
  const Heartbeat alive("skeletal precompute, " + std::to_string(pre.in.rest.V.rows()) + " vertices");
  pre.options.cutoff = s.cutoff;
  pre.options.pin = s.pin == "translation" ? PinMode::kTranslation : PinMode::kRootHandle;
  // Every handle vertex a positional constraint moved by its bone (thesis 2.7): Dirichlet pins.
  pre.options.all_handles = s.pin == "all-handles";
  pre.options.root_bone = s.root;
  if (pre.in.rig) {
    // Rig jobs: the rig pins the root the checks chose (a rig's root joints often carry no handle),
    // and each part without a root-handle vertex by its own dominant bone (lib/skinning/README.md).
    pre.options.root_bone = pre.root_bone;
    pre.options.part_pins = true;
  }
  pre.source = s.handles.empty() ? job.file : s.handles;
  if (s.weights == "asset" && pre.in.rig) {
    // The rig file's skin weights in place of the harmonic fields (issue 16): nothing to solve or cache.
    auto f = std::make_shared<InfluenceFields>();
    f->W = Eigen::MatrixXd(pre.in.rig->weights);
    f->bones_without_handle = pre.in.rig->unweighted_bones;
    f->min_value = f->W.size() ? f->W.minCoeff() : 0;
    f->max_value = f->W.size() ? f->W.maxCoeff() : 0;
    pre.fields = std::move(f);
  } else {
    pre.fields = cached_fields(pre, cache);
  }
  pre.precompute_ms = ms_since(t0);
  return pre;
}

}  // namespace deform
