// The context method (thesis 2.3.3-2.5): the Poisson rig of 2.3.2, the examples encoded at anchor
// faces (anchors stage, skeletal_anchors.hpp), and per frame WPSD weights at the anchors, the
// blend of eq. 2.4, reconstruction through the harmonic bases and one Poisson stitch (eq. 2.3).
#include <memory>

#include "core/parallel.hpp"
#include "pipeline/skeletal_anchors.hpp"
#include "pipeline/skeletal_method.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/wpsd.hpp"

namespace deform {
namespace {

struct ContextRuntime {
  std::shared_ptr<const SkeletalDeformer> rig;
  ContextAnchors anchors;
  WpsdModel wpsd;  // rows: anchors

  /// Per-face A_m (eq. 2.4 at the anchors, then d' = sum u_i d_i of section 2.5) composed with R(f).
  std::vector<Eigen::Matrix3d> gradients(const SkeletalFramePose& pose) const {
    const int A = static_cast<int>(anchors.faces.size()), D = anchors.examples;
    const Eigen::MatrixXd a = wpsd_weights(wpsd, pose.relative_rotvecs);  // A by D+1
    // Blend: log Q and S linearly with the weights, the rest pose (identity) as example 0.
    Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> blended(A, 9);
    const Eigen::Matrix<double, 1, 9> id = identity_encoding();
    for (int i = 0; i < A; ++i) {
      Eigen::Matrix<double, 1, 9> v = a(i, 0) * id;
      for (int j = 0; j < D; ++j) v += a(i, j + 1) * anchors.values.row(static_cast<Eigen::Index>(j) * A + i);
      blended.row(i) = v;
    }
    std::vector<Eigen::Matrix3d> S = rig->face_rotations(pose.transforms, pose.hints.empty() ? nullptr : &pose.hints);
    const SparseWeights& u = anchors.bases;
    parallel_for(static_cast<long>(S.size()), 2048, [&](long begin, long end) {
      for (long m = begin; m < end; ++m) {
        Eigen::Matrix<double, 1, 9> d = Eigen::Matrix<double, 1, 9>::Zero();
        for (int e = u.offset[m]; e < u.offset[m + 1]; ++e) d += u.weight[e] * blended.row(u.bone[e]);
        S[m] = S[m] * decode_transform(d.data());
      }
    });
    return S;
  }
};

}  // namespace

SkeletalMethodUnit prepare_context_method(const Job& job, const SkeletalPrecompute& pre, StageCache& cache, Stage last) {
  auto rt = std::make_shared<ContextRuntime>();
  rt->rig = std::make_shared<const SkeletalDeformer>(pre.in.rest, pre.in.skeleton, pre.in.handles, pre.fields.W,
                                                     pre.options, pre.source);
  SkeletalMethodUnit unit;
  unit.summary["factor_nonzeros"] = rt->rig->stitcher().factor_nonzeros();
  if (last == Stage::kPrecompute) return unit;
  rt->anchors = context_anchors(job, pre, *rt->rig, cache);
  const ContextAnchors& an = rt->anchors;
  // WPSD on the anchors only (section 2.4: the per-frame pose-space work is on anchors).
  const Eigen::MatrixXd H = face_averages(pre.in.rest.F, pre.fields.W);
  Eigen::MatrixXd Ha(static_cast<Eigen::Index>(an.faces.size()), H.cols());
  for (size_t i = 0; i < an.faces.size(); ++i) Ha.row(static_cast<Eigen::Index>(i)) = H.row(an.faces[i]);
  rt->wpsd = wpsd_model(joint_influences(Ha, pre.in.skeleton.bone_parent), an.poses);
  nlohmann::json& s = unit.summary;
  s["examples"] = an.examples;
  s["anchors"] = an.faces.size();
  s["anchor_fraction"] = double(an.faces.size()) / double(pre.in.rest.F.rows());
  s["anchor_stored_scalars"] = 9L * an.examples * static_cast<long>(an.faces.size());
  s["anchor_rotation_error"] = an.rotation_error;
  s["anchor_skew_error"] = an.skew_error;
  s["anchor_rounds"] = an.rounds;
  s["anchor_field_error"] = an.field_error;
  s["anchor_stored_field_error"] = an.stored_field_error;
  if (job.skeletal.anchor_tolerance > 0) s["anchor_tolerance_met"] = an.tolerance_met;
  s["anchor_basis_entries"] = an.bases.weight.size();
  s["anchors_ms"] = an.stage_ms;
  s["anchor_select_ms"] = an.select_ms;
  s["anchor_select_cpu_ms"] = an.select_cpu_ms;
  if (last != Stage::kSolve) return unit;
  unit.solve = [rt](const SkeletalFramePose& pose, nlohmann::json& report) {
    PoissonStats stats;
    Eigen::MatrixXd X = rt->rig->stitch(rt->gradients(pose), pose.transforms, &stats);
    report["relative_residual"] = stats.relative_residual;
    return X;
  };
  return unit;
}

}  // namespace deform
