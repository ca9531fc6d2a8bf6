// The anchors stage of the context method (skeletal_anchors.hpp): encode the examples at their own
// poses (2.3.3), choose the anchor faces greedily (2.4, eq. 2.5), precompute the harmonic bases and
// fit the stored anchor values, first in field space, then in vertex space through the Poisson stitch.
#include "skeletal_job/skeletal_anchors.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/parallel.hpp"
#include "core/stopwatch.hpp"
#include "mesh/bounding_box.hpp"
#include "skeletal_job/anchors_entry.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/anchor_vertex_fit.hpp"
#include "skinning/poisson_pins.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/wpsd.hpp"

namespace deform {
namespace {

/// Anchor values fitted in least squares through the truncated bases, min |U d_a - d| over all faces
/// per example and column, rather than the anchor faces' own values (section 2.4 samples them). The
/// examples' fields are not smooth at every face (the human's have folds where single faces turn by
/// more than a radian); a sampled outlier would spread over its whole basis, the fit spreads the
/// field's local average instead. With every face an anchor U = I and both agree.
///
/// The squares are weighted by face area, sum_f area_f |(U d_a)(f) - d(f)|^2: the norm in which the
/// Poisson stitch (eq. 2.3) weighs a face's gradient, so the fit spends its freedom where the
/// vertices feel it (docs/PERFORMANCE_HISTORY.md, "Context method, third pass").
///
/// @param u          #F rows of the truncated bases
/// @param anchors    #A
/// @param enc        D encoded examples (#F by 9)
/// @param face_area  #F rest face areas
/// @return           D*#A by 9 (example j's anchor i at row j*#A + i)
Eigen::MatrixXd fitted_anchor_values(const SparseWeights& u, int anchors, const std::vector<EncodedExample>& enc,
                                     const Eigen::VectorXd& face_area) {
  std::vector<Eigen::Triplet<double>> t;
  for (int m = 0; m < u.rows(); ++m)
    for (int e = u.offset[m]; e < u.offset[m + 1]; ++e) t.emplace_back(m, u.bone[e], u.weight[e]);
  Eigen::SparseMatrix<double> U(u.rows(), anchors);
  U.setFromTriplets(t.begin(), t.end());
  // Scaled to mean 1: the normal equations keep the magnitude of the unweighted ones.
  const Eigen::VectorXd w = face_area / face_area.mean();
  const Eigen::SparseMatrix<double> Ut = U.transpose() * w.asDiagonal();
  const Eigen::SparseMatrix<double> M = Ut * U;
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(M);
  if (ldlt.info() != Eigen::Success) throw RuntimeFailure("anchors: the least-squares fit of the anchor values failed");
  Eigen::MatrixXd values(static_cast<Eigen::Index>(enc.size()) * anchors, kEncodedColumns);
  for (size_t j = 0; j < enc.size(); ++j)
    values.middleRows(static_cast<Eigen::Index>(j) * anchors, anchors) = ldlt.solve(Ut * enc[j].values);
  return values;
}

/// The stage's cache key: everything the stage reads. The encoding and the selection read the rest
/// mesh, the fields (rest mesh, handles, bone count: kSkeletalFieldsStage's key), the cut-off, the
/// budget, the tolerance and the examples' contents; the face rotations of the example poses read
/// the skeleton (its joints and bones: forward kinematics); the vertex fit runs through the Poisson
/// rig, so it reads the pin mode and the root bone (its handle's vertices are the pins, its transform
/// places the stitched example) as well. A rig job adds its fields W themselves (asset weights do not
/// follow from the handles), and its part pins (each part's pins and bones).
ContentHash anchors_key(const ContextSpec& spec, const SkeletalPrecompute& pre, const std::vector<LoadedExample>& loaded,
                        int budget) {
  ContentHash key;
  key.add(std::string_view("context-anchors-4"));
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pre.in.handles.data(), sizeof(int) * pre.in.handles.size());
  key.add(static_cast<int64_t>(pre.in.skeleton.bone_count()));
  key.add(pre.options.cutoff);
  key.add(static_cast<int64_t>(budget));
  key.add(spec.anchor_tolerance);
  for (const LoadedExample& e : loaded) {
    key.add(e.V.data(), sizeof(double) * e.V.size());
    key.add(e.rotvecs.data(), sizeof(double) * e.rotvecs.size());
    for (const Eigen::Quaterniond& q : e.quats) key.add(q.coeffs().data(), sizeof(double) * 4);
  }
  const Skeleton& sk = pre.in.skeleton;
  key.add(std::string_view("skeleton"));
  key.add(static_cast<int64_t>(sk.joints.rows()));
  key.add(sk.joints.data(), sizeof(double) * sk.joints.size());
  key.add(sk.bones.data(), sizeof(int) * sk.bones.size());
  key.add(std::string_view("rig"));
  key.add(static_cast<int64_t>(pre.options.pin == PinMode::kRootHandle ? 0 : 1));
  key.add(static_cast<int64_t>(pre.root_bone));
  if (pre.in.rig) {  // a rig job: its fields may be the file's weights, not the handles' harmonic ones
    key.add(std::string_view("rig-fields"));
    key.add(pre.fields->W.data(), sizeof(double) * pre.fields->W.size());
  }
  if (pre.options.all_handles) {
    // All-handle pins (thesis 2.7): every handle vertex is pinned by its own bone.
    const StitchPins pins = all_handle_pins(pre.in.handles);
    key.add(std::string_view("all-handle-pins"));
    key.add(pins.vertices.data(), sizeof(int) * pins.vertices.size());
    key.add(pins.bones.data(), sizeof(int) * pins.bones.size());
  } else if (pre.options.part_pins) {
    // Part pins: the stitched examples follow each part's own pinned bone (stitch_pins).
    const StitchPins pins = stitch_pins(pre.in.rest.F, pre.in.handles, pre.root_bone, true);
    key.add(std::string_view("part-pins"));
    key.add(pins.vertices.data(), sizeof(int) * pins.vertices.size());
    key.add(pins.bones.data(), sizeof(int) * pins.bones.size());
  }
  return key;
}

/// The key record's description of the stage's inputs.
std::string anchors_inputs(const SkeletalPrecompute& pre, size_t examples, int budget) {
  char line[200];
  std::snprintf(line, sizeof line, "%d faces, %zu examples, budget %d anchors, cut-off %g, pin %s, root bone %d",
                static_cast<int>(pre.in.rest.F.rows()), examples, budget, pre.options.cutoff,
                pre.options.all_handles ? "all-handles" : pre.options.pin == PinMode::kRootHandle ? "root-handle" : "translation",
                pre.root_bone);
  return line;
}

/// Figures of a computed stage that its cache entry does not keep (0 on a hit).
struct AnchorStageTimes {
  double ms = 0, select_ms = 0, select_cpu_ms = 0, fit_ms = 0, fit_rms_start = 0, fit_rms = 0;
};

/// The stage computed on a cache miss, in named steps sharing the examples' encodings.
class AnchorStage {
 public:
  AnchorStage(const ContextSpec& spec, const SkeletalPrecompute& pre, const SkeletalDeformer& rig,
              const std::vector<LoadedExample>& loaded, int budget)
      : spec_(spec), pre_(pre), rig_(rig), loaded_(loaded), budget_(budget),
        faces_(static_cast<int>(pre.in.rest.F.rows())) {}

  ContextAnchors compute(AnchorStageTimes& t) {
    const auto t0 = std::chrono::steady_clock::now();
    encode_examples();
    const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(pre_.in.rest.F);
    select(L, t);
    if (static_cast<int>(a_.faces.size()) == faces_) every_face_an_anchor();
    else fit_values(L, t);
    t.ms = ms_since(t0);
    return std::move(a_);
  }

 private:
  /// Each example unposed by the face rotations of its own pose and encoded per face (2.3.3).
  void encode_examples() {
    a_.examples = static_cast<int>(loaded_.size());
    a_.poses.resize(a_.examples, 3 * pre_.in.skeleton.bone_count());
    for (size_t i = 0; i < loaded_.size(); ++i) {
      a_.poses.row(static_cast<Eigen::Index>(i)) = pose_row(loaded_[i].rotvecs);
      transforms_.push_back(forward_kinematics(pre_.in.skeleton, loaded_[i].quats));
      rotations_.push_back(rig_.face_rotations(transforms_.back()));
      enc_.push_back(encode_example(pre_.in.rest.V, loaded_[i].V, pre_.in.rest.F, rotations_.back(),
                                    spec_.examples[i].mesh, example_path(spec_, i, "mesh")));
    }
  }

  /// The greedy selection (2.4), and each example's values sampled at the anchors.
  void select(const Eigen::SparseMatrix<double>& L, AnchorStageTimes& t) {
    const std::clock_t c0 = std::clock();
    const auto t1 = std::chrono::steady_clock::now();
    const AnchorSelection sel = select_anchors(L, dual_adjacency(pre_.in.rest.F), enc_, budget_, spec_.anchor_tolerance);
    t.select_ms = ms_since(t1);
    t.select_cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
    a_.faces = sel.faces;
    a_.error = sel.error;
    a_.kind = sel.kind;
    a_.rotation_error = sel.final_rotation_error;
    a_.skew_error = sel.final_skew_error;
    a_.rounds = sel.rounds;
    a_.field_error = sel.field_error;
    a_.tolerance_met = sel.tolerance_met;
    const int A = static_cast<int>(a_.faces.size());
    a_.values.resize(static_cast<Eigen::Index>(a_.examples) * A, kEncodedColumns);
    for (int j = 0; j < a_.examples; ++j)
      for (int i = 0; i < A; ++i) a_.values.row(static_cast<Eigen::Index>(j) * A + i) = enc_[j].values.row(a_.faces[i]);
  }

  /// Every face an anchor: u_i = delta (no solve, no truncation), the sampled values exact.
  void every_face_an_anchor() {
    a_.bases.offset.assign(1, 0);
    std::vector<int> where(faces_);
    for (int i = 0; i < faces_; ++i) where[a_.faces[i]] = i;
    for (int f = 0; f < faces_; ++f) {
      a_.bases.bone.push_back(where[f]);
      a_.bases.weight.push_back(1.0);
      a_.bases.offset.push_back(f + 1);
    }
  }

  /// Harmonic bases (2.5), anchor values fitted in field space, then in vertex space.
  void fit_values(const Eigen::SparseMatrix<double>& L, AnchorStageTimes& t) {
    const int A = static_cast<int>(a_.faces.size());
    a_.bases = harmonic_bases(L, a_.faces, pre_.options.cutoff, kMaxBasisEntries);
    a_.values = fitted_anchor_values(a_.bases, A, enc_, face_areas());
    fit_in_vertex_space(t);
    std::vector<Eigen::MatrixXd> rec;
    for (int j = 0; j < a_.examples; ++j)
      rec.push_back(reconstruct_from_bases(a_.bases, a_.values.middleRows(static_cast<Eigen::Index>(j) * A, A)));
    a_.stored_field_error = relative_field_error(enc_, rec);
  }

  Eigen::VectorXd face_areas() const {
    const Eigen::MatrixXd& V = pre_.in.rest.V;
    const Eigen::MatrixXi& F = pre_.in.rest.F;
    Eigen::VectorXd area(faces_);
    for (int f = 0; f < faces_; ++f) {
      const Eigen::Vector3d e1 = (V.row(F(f, 1)) - V.row(F(f, 0))).transpose();
      const Eigen::Vector3d e2 = (V.row(F(f, 2)) - V.row(F(f, 0))).transpose();
      area(f) = 0.5 * e1.cross(e2).norm();  // > 0: the rig refuses degenerate rest faces
    }
    return area;
  }

  /// The field fit refined at each example's own pose (anchor_vertex_fit.hpp; figures:
  /// docs/PERFORMANCE.md, "Context method"; history: its "fourth pass"). The examples are independent: one task per group of them (the Poisson
  /// back-substitutions are serial, so the tasks are what uses a second core), and a group's fits
  /// share each sweep of the factor (up to 4, what bounds the fit). Each fit is the same bytes in any
  /// group, so the groups may follow the thread count.
  void fit_in_vertex_space(AnchorStageTimes& t) {
    const auto f0 = std::chrono::steady_clock::now();
    const int A = static_cast<int>(a_.faces.size());
    const double diagonal = bounding_box_diagonal(pre_.in.rest.V);
    std::vector<VertexFitResult> fits(a_.examples);
    std::vector<Eigen::MatrixXd> starts(a_.examples);
    for (int j = 0; j < a_.examples; ++j) starts[j] = a_.values.middleRows(static_cast<Eigen::Index>(j) * A, A);
    const int group = std::clamp((a_.examples + thread_count() - 1) / thread_count(), 1, 4);
    const int groups = (a_.examples + group - 1) / group;
    parallel_tasks(groups, [&](long g) {
      std::vector<VertexFitExample> batch;
      for (long j = g * group; j < std::min<long>(a_.examples, (g + 1) * group); ++j)
        batch.push_back({&transforms_[j], &rotations_[j], &starts[j], &loaded_[j].V});
      const std::vector<VertexFitResult> done = fit_anchor_values_to_vertices(rig_, batch, a_.bases);
      for (size_t k = 0; k < done.size(); ++k) fits[g * group + static_cast<long>(k)] = done[k];
    });
    for (int j = 0; j < a_.examples; ++j) {
      const VertexFitResult& fit = fits[j];
      a_.values.middleRows(static_cast<Eigen::Index>(j) * A, A) = fit.values;
      t.fit_rms_start = std::max(t.fit_rms_start, fit.start_rms / diagonal);
      t.fit_rms = std::max(t.fit_rms, fit.rms / diagonal);
      char line[200];
      std::snprintf(line, sizeof line, "anchors: example %d fitted in vertex space: RMS %.3g -> %.3g of the diagonal (%d steps)",
                    j, fit.start_rms / diagonal, fit.rms / diagonal, fit.steps);
      log_info(line);
    }
    t.fit_ms = ms_since(f0);
  }

  const ContextSpec& spec_;
  const SkeletalPrecompute& pre_;
  const SkeletalDeformer& rig_;
  const std::vector<LoadedExample>& loaded_;
  const int budget_, faces_;
  ContextAnchors a_;
  std::vector<EncodedExample> enc_;
  std::vector<BoneTransforms> transforms_;
  std::vector<std::vector<Eigen::Matrix3d>> rotations_;
};

}  // namespace

ContextAnchors context_anchors(const ContextSpec& spec, const SkeletalPrecompute& pre, const SkeletalDeformer& rig,
                               StageCache& cache) {
  const std::vector<LoadedExample> loaded = load_context_examples(spec, pre.in);
  const int faces = static_cast<int>(pre.in.rest.F.rows());
  const int budget = anchor_budget(spec, faces);
  AnchorStageTimes t;
  const Blob blob = cache.get_or_compute(
      kSkeletalAnchorsStage, anchors_key(spec, pre, loaded, budget), anchors_inputs(pre, loaded.size(), budget),
      [&] { return anchors_to_blob(AnchorStage(spec, pre, rig, loaded, budget).compute(t)); },
      [&](const Blob& b) { return anchors_mismatch(b, faces, static_cast<int>(loaded.size()), pre.in.skeleton.bone_count()); });
  ContextAnchors a = anchors_from_blob(blob);
  char line[256];
  std::snprintf(line, sizeof line, "anchors: %zu of %d faces (%.2f%%), relative field error %.3g (stored, truncated bases: %.3g)",
                a.faces.size(), faces, 100.0 * double(a.faces.size()) / faces, a.field_error, a.stored_field_error);
  log_info(line);
  // On a cache hit as well: the job asked for an error the budget did not allow.
  if (spec.anchor_tolerance > 0 && !a.tolerance_met)
    log_warning(spec.file + ": /anchors/tolerance: " + std::to_string(a.faces.size()) + " anchors (the budget) reach a " +
                "relative field error of " + std::to_string(a.field_error) + ", above the tolerance " +
                std::to_string(spec.anchor_tolerance) + "; raise the fraction or count to reach it");
  a.stage_ms = t.ms;
  a.select_ms = t.select_ms;
  a.select_cpu_ms = t.select_cpu_ms;
  a.fit_ms = t.fit_ms;
  a.fit_rms_start = t.fit_rms_start;
  a.fit_rms = t.fit_rms;
  return a;
}

nlohmann::json anchor_figures(const ContextAnchors& a, const ContextSpec& spec) {
  nlohmann::json j;
  j["stored_scalars"] = 9L * a.examples * static_cast<long>(a.faces.size());
  j["rotation_error"] = a.rotation_error;
  j["skew_error"] = a.skew_error;
  j["field_error"] = a.field_error;
  j["stored_field_error"] = a.stored_field_error;
  if (spec.anchor_tolerance > 0) j["tolerance_met"] = a.tolerance_met;
  return j;
}

void write_anchors_export(const ContextAnchors& a, const ContextSpec& spec, int faces, const std::string& path) {
  nlohmann::json j = anchor_figures(a, spec);
  j["faces"] = a.faces;
  j["error"] = a.error;
  std::vector<std::string> kinds;
  for (char k : a.kind) kinds.push_back(k == 's' ? "seed" : k == 'r' ? "rotation" : "skew");
  j["kind"] = kinds;
  j["face_count"] = faces;
  j["examples"] = a.examples;
  if (spec.anchor_tolerance > 0) j["tolerance"] = spec.anchor_tolerance;
  j["error_units"] = "error: rotation anchors radians between reconstructed and true Q, skew anchors Frobenius norm "
                     "of S; field_error: relative RMS of the 9 encoded scalars over faces and examples (anchors.tolerance)";
  write_text_atomic(path, j.dump(1) + "\n");
}

}  // namespace deform
