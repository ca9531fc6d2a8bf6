// The context method (thesis 2.3.3-2.5): the Poisson rig of 2.3.2, the examples encoded at anchor
// faces (its anchors stage, skeletal_anchors.hpp), and per frame WPSD weights at the anchors, spread
// through the harmonic bases, the per-face blend of eq. 2.4 and one Poisson stitch (eq. 2.3).
#include <algorithm>
#include <memory>

#include "core/parallel.hpp"
#include "skeletal_job/context_examples.hpp"
#include "skeletal_job/skeletal_anchors.hpp"
#include "skeletal_job/skeletal_method.hpp"
#include "skeletal_job/skeletal_poisson_rig.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/context_blend.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/wpsd.hpp"

namespace deform {
namespace {

struct ContextRuntime {
  std::shared_ptr<const SkeletalDeformer> rig;
  ContextAnchors anchors;
  WpsdModel wpsd;  // rows: anchors
  /// Example j's fields at every face through the bases less the identity, d'_j - id with
  /// d'_j = sum_i u_i d_ij (section 2.5), in the per-face kernel's blocks, the S parts applied to
  /// the corner gradients (context_blend.hpp); made at prepare time from the 9 x D x #A stored
  /// scalars (not cached).
  ContextFaceFields example_fields;

  /// Per-face A_m (eq. 2.4) composed with R(f) and applied to the face's corner gradients: the
  /// divergence's corner terms (PoissonStitcher::solve_corner_terms), 3#F by 3, into `terms`
  /// (resized once, then reused; context_blend.hpp says why corner terms). The WPSD weights are
  /// computed at the anchors only (section 2.4) and spread to every face through the same harmonic
  /// bases, w(m) = sum_i u_i(m) a_i, a smooth field since they follow the influences; each face
  /// then blends its own reconstructed example fields with them. Blending at the anchors and spreading the blend instead (sum_i u_i a_i
  /// d_i) weights the fitted anchor values one by one: they are least-squares coefficients, not samples
  /// of a smooth field, and their cancellation breaks when neighbouring anchors get different weights
  /// (docs/PERFORMANCE_HISTORY.md, "Context method, second pass").
  void corner_terms(const SkeletalFramePose& pose, Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms) const {
    // The frame's anchor weights in the kernel's padded rows; the buffer is the thread's own and
    // keeps its storage from frame to frame (frames run concurrently, one per thread).
    thread_local ContextAnchorWeights buffer;
    // A named reference: inside the lambda below, `buffer` would name the worker thread's own.
    ContextAnchorWeights& aw = buffer;
    context_anchor_weights(wpsd_weights(wpsd, pose.relative_rotvecs), aw);  // #A by D+1
    // R(f) S(f): with a stretching pose the kernel's R(m) exp(log Q) S becomes R(f) S(f) A_f, the
    // example's correction applied in the rest frame before the pose's stretch and rotation.
    const std::vector<Eigen::Matrix3d> R =
        rig->face_transforms(pose.transforms, pose.hints.empty() ? nullptr : &pose.hints);
    terms.resize(3 * static_cast<Eigen::Index>(R.size()), 3);
    const long blocks = (static_cast<long>(R.size()) + kContextLanes - 1) / kContextLanes;
    parallel_for(blocks, 512, [&](long begin, long end) {
      blend_context_faces(example_fields, anchors.bases, aw, R, terms, begin, end);
    });
  }
};

class ContextMethod : public SkeletalMethod {
 public:
  explicit ContextMethod(SkeletalMethodFields& f) : spec_(read_context_spec(f.top, *f.job)) {}

  SkeletalSystem system() const override { return SkeletalSystem::kPoissonStitch; }
  bool has_anchors_stage() const override { return true; }

  std::vector<std::string> input_files() const override { return example_input_files(spec_); }

  /// The examples as the anchors stage reads them, so that a bad example fails here and not in run.
  void validate(const SkeletalInputs& in, nlohmann::json& figures) const override {
    figures["examples"] = load_context_examples(spec_, in).size();
  }

  void prepare(const SkeletalPrecompute& pre, StageCache& cache, Stage last, nlohmann::json& summary) override {
    // The Poisson rig's factor from the stage cache, as the poisson method: a warm task does not refactor.
    rt_->rig = skeletal_poisson_rig(pre, cache);
    summary["factor_nonzeros"] = rt_->rig->stitcher().factor_nonzeros();
    if (pre.options.part_pins) summary["part_pinned_components"] = rt_->rig->pins().part_pinned;
    if (last == Stage::kPrecompute) return;
    rt_->anchors = context_anchors(spec_, pre, *rt_->rig, cache);
    rt_->wpsd = anchor_wpsd_model(pre);
    add_anchor_summary(pre, summary);
    if (last == Stage::kSolve) rt_->example_fields = example_fields(pre);
  }

  Eigen::MatrixXd solve(const SkeletalFramePose& pose, nlohmann::json& report) const override {
    PoissonStats stats;
    // The thread's own buffer, kept from frame to frame: 3#F by 3 fresh pages per frame cost more
    // than filling them on this kind of machine.
    thread_local Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> terms;
    rt_->corner_terms(pose, terms);
    Eigen::MatrixXd X = rt_->rig->stitch_corner_terms(terms, pose.transforms, &stats);
    report["relative_residual"] = stats.relative_residual;
    return X;
  }

  void export_anchors(const SkeletalPrecompute& pre, StageCache& cache, const std::string& path) const override {
    const ContextAnchors a = context_anchors(spec_, pre, *skeletal_poisson_rig(pre, cache), cache);
    write_anchors_export(a, spec_, static_cast<int>(pre.in.rest.F.rows()), path);
  }

 private:
  /// WPSD on the anchors only (section 2.4: the per-frame pose-space work is on anchors).
  WpsdModel anchor_wpsd_model(const SkeletalPrecompute& pre) const {
    const ContextAnchors& an = rt_->anchors;
    const Eigen::MatrixXd H = face_averages(pre.in.rest.F, pre.fields->W);
    Eigen::MatrixXd Ha(static_cast<Eigen::Index>(an.faces.size()), H.cols());
    for (size_t i = 0; i < an.faces.size(); ++i) Ha.row(static_cast<Eigen::Index>(i)) = H.row(an.faces[i]);
    return wpsd_model(joint_influences(Ha, pre.in.skeleton.bone_parent), an.poses);
  }

  void add_anchor_summary(const SkeletalPrecompute& pre, nlohmann::json& s) const {
    const ContextAnchors& an = rt_->anchors;
    const nlohmann::json figures = anchor_figures(an, spec_);
    for (auto it = figures.begin(); it != figures.end(); ++it) s["anchor_" + it.key()] = it.value();
    s["examples"] = an.examples;
    s["anchors"] = an.faces.size();
    s["anchor_fraction"] = double(an.faces.size()) / double(pre.in.rest.F.rows());
    s["anchor_rounds"] = an.rounds;
    s["anchor_basis_entries"] = an.bases.weight.size();
    s["anchors_ms"] = an.stage_ms;
    s["anchor_select_ms"] = an.select_ms;
    s["anchor_select_cpu_ms"] = an.select_cpu_ms;
    s["anchor_vertex_fit_ms"] = an.fit_ms;
    s["anchor_vertex_fit_rms_start"] = an.fit_rms_start;
    s["anchor_vertex_fit_rms"] = an.fit_rms;
  }

  /// Example j's fields at every face through the bases, less the identity (ContextRuntime).
  ContextFaceFields example_fields(const SkeletalPrecompute& pre) const {
    const ContextAnchors& an = rt_->anchors;
    const int A = static_cast<int>(an.faces.size());
    Eigen::MatrixXd fields(pre.in.rest.F.rows(), 9 * an.examples);
    for (int j = 0; j < an.examples; ++j)
      fields.middleCols(9 * j, 9) =
          reconstruct_from_bases(an.bases, an.values.middleRows(static_cast<Eigen::Index>(j) * A, A)).rowwise() -
          identity_encoding();
    return context_face_fields(fields, rt_->rig->stitcher().corner_gradients());
  }

  ContextSpec spec_;
  std::shared_ptr<ContextRuntime> rt_ = std::make_shared<ContextRuntime>();
};

}  // namespace

std::unique_ptr<SkeletalMethod> make_context_method(SkeletalMethodFields& fields) {
  return std::make_unique<ContextMethod>(fields);
}

}  // namespace deform
