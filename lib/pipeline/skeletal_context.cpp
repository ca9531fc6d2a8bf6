// The context method (thesis 2.3.3-2.5): the Poisson rig of 2.3.2, the examples encoded at anchor
// faces (anchors stage, skeletal_anchors.hpp), and per frame WPSD weights at the anchors, spread
// through the harmonic bases, the per-face blend of eq. 2.4 and one Poisson stitch (eq. 2.3).
#include <algorithm>
#include <memory>

#include "core/parallel.hpp"
#include "pipeline/skeletal_anchors.hpp"
#include "pipeline/skeletal_method.hpp"
#include "pipeline/skeletal_poisson_rig.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/wpsd.hpp"

namespace deform {
namespace {

/// Examples whose weights one pass over a face's basis entries sums at once (independent sums in
/// registers; summing one example after the other made each a chain of dependent additions).
constexpr int kWeightChunk = 4;

struct ContextRuntime {
  std::shared_ptr<const SkeletalDeformer> rig;
  ContextAnchors anchors;
  WpsdModel wpsd;  // rows: anchors
  /// #F by 9D: example j's fields at every face through the bases less the identity, d'_j - id with
  /// d'_j = sum_i u_i d_ij (section 2.5), columns 9j..9j+8; made at prepare time from the 9 x D x #A
  /// stored scalars (not cached).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> example_fields;

  /// Per-face A_m (eq. 2.4) composed with R(f). The WPSD weights are computed at the anchors only
  /// (section 2.4) and spread to every face through the same harmonic bases, w(m) = sum_i u_i(m) a_i,
  /// a smooth field since they follow the influences; each face then blends its own reconstructed
  /// example fields with them. Blending at the anchors and spreading the blend instead (sum_i u_i a_i
  /// d_i) weights the fitted anchor values one by one: they are least-squares coefficients, not samples
  /// of a smooth field, and their cancellation breaks when neighbouring anchors get different weights
  /// (on the human at 2% anchors 3.0e-3 of the diagonal from the 100% result over the animation,
  /// against 1.5e-3 this way; at the example poses both are the same).
  std::vector<Eigen::Matrix3d> gradients(const SkeletalFramePose& pose) const {
    const int D = anchors.examples;
    const int A = static_cast<int>(anchors.faces.size());
    const int chunks = (D + kWeightChunk - 1) / kWeightChunk, padded = chunks * kWeightChunk;
    const Eigen::MatrixXd a = wpsd_weights(wpsd, pose.relative_rotvecs);  // #A by D+1
    // The examples' weights per anchor, padded to whole chunks (zeros) so that the per-face gather
    // below runs kWeightChunk independent sums in registers; column 0 (the rest pose) is implicit.
    std::vector<double> aw(static_cast<size_t>(A) * padded, 0.0);
    for (int i = 0; i < A; ++i)
      for (int j = 0; j < D; ++j) aw[static_cast<size_t>(i) * padded + j] = a(i, j + 1);
    std::vector<Eigen::Matrix3d> S = rig->face_rotations(pose.transforms, pose.hints.empty() ? nullptr : &pose.hints);
    const SparseWeights& u = anchors.bases;
    const Eigen::Matrix<double, 1, 9> id = identity_encoding();
    parallel_for(static_cast<long>(S.size()), 2048, [&](long begin, long end) {
      for (long m = begin; m < end; ++m) {
        const int e0 = u.offset[m], e1 = u.offset[m + 1];
        const double* f = example_fields.row(m).data();
        // The weights sum to 1 (WPSD rows, bases rescaled to 1), so the rest pose's share is implicit:
        // d = id + sum_j w_j(m) (d'_j(m) - id), w_j(m) = sum_i u_i(m) a_ij.
        Eigen::Matrix<double, 1, 9> d = id;
        for (int c = 0; c < chunks; ++c) {
          const int j0 = c * kWeightChunk;
          double acc[kWeightChunk] = {};
          for (int e = e0; e < e1; ++e) {
            const double* row = aw.data() + static_cast<size_t>(u.bone[e]) * padded + j0;
            const double ue = u.weight[e];
            for (int k = 0; k < kWeightChunk; ++k) acc[k] += ue * row[k];
          }
          const int jn = std::min(kWeightChunk, D - j0);
          for (int k = 0; k < jn; ++k) d += acc[k] * Eigen::Map<const Eigen::Matrix<double, 1, 9>>(f + 9 * (j0 + k));
        }
        S[m] = rotation_times_decoded(S[m], d.data());
      }
    });
    return S;
  }
};

}  // namespace

SkeletalMethodUnit prepare_context_method(const Job& job, const SkeletalPrecompute& pre, StageCache& cache, Stage last) {
  auto rt = std::make_shared<ContextRuntime>();
  // The Poisson rig's factor from the stage cache, as the poisson method: a warm task does not refactor.
  rt->rig = skeletal_poisson_rig(pre, cache);
  SkeletalMethodUnit unit;
  unit.summary["factor_nonzeros"] = rt->rig->stitcher().factor_nonzeros();
  if (last == Stage::kPrecompute) return unit;
  rt->anchors = context_anchors(job, pre, *rt->rig, cache);
  const ContextAnchors& an = rt->anchors;
  // WPSD on the anchors only (section 2.4: the per-frame pose-space work is on anchors).
  const Eigen::MatrixXd H = face_averages(pre.in.rest.F, pre.fields->W);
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
  s["anchor_vertex_fit_ms"] = an.fit_ms;
  s["anchor_vertex_fit_rms_start"] = an.fit_rms_start;
  s["anchor_vertex_fit_rms"] = an.fit_rms;
  if (last != Stage::kSolve) return unit;
  const int A = static_cast<int>(an.faces.size());
  rt->example_fields.resize(pre.in.rest.F.rows(), 9 * an.examples);
  for (int j = 0; j < an.examples; ++j)
    rt->example_fields.middleCols(9 * j, 9) =
        reconstruct_from_bases(an.bases, an.values.middleRows(static_cast<Eigen::Index>(j) * A, A)).rowwise() -
        identity_encoding();
  unit.solve = [rt](const SkeletalFramePose& pose, nlohmann::json& report) {
    PoissonStats stats;
    Eigen::MatrixXd X = rt->rig->stitch(rt->gradients(pose), pose.transforms, &stats);
    report["relative_residual"] = stats.relative_residual;
    return X;
  };
  return unit;
}

}  // namespace deform
