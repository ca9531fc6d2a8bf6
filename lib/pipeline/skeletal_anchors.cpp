#include "pipeline/skeletal_anchors.hpp"

#include <Eigen/SparseCholesky>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/parallel.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "pipeline/skeletal_poisson_rig.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/anchor_vertex_fit.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/wpsd.hpp"

namespace deform {
namespace {

struct LoadedExample {
  Eigen::MatrixXd V;       // #V by 3
  Eigen::MatrixXd rotvecs; // #B by 3 relative rotation vectors
  std::vector<Eigen::Quaterniond> quats;
};

/// " (job.json: /examples/i/mesh)": which example a file's message is about (one file may serve several).
std::string example_path(const Job& job, size_t index, const char* field) {
  return " (" + job.file + ": /examples/" + std::to_string(index) + "/" + field + ")";
}

/// Runs `read`, adding the job's JSON path to an input error from the file it reads.
template <class Read>
auto at_example_path(const std::string& where, Read&& read) {
  try {
    return read();
  } catch (const InputError& e) {
    throw InputError("", e.what() + where);
  }
}

LoadedExample load_example(const Job& job, size_t index, const SkeletalInputs& in) {
  const ExampleSpec& spec = job.skeletal.examples[index];
  const std::string where = "/examples/" + std::to_string(index);
  const std::string mesh_at = example_path(job, index, "mesh"), pose_at = example_path(job, index, "pose");
  const int bones = in.skeleton.bone_count();
  LoadedExample ex;
  const TriMesh m = at_example_path(mesh_at, [&] { return read_mesh(spec.mesh); });
  if (m.V.rows() != in.rest.V.rows())
    throw InputError(spec.mesh, "the example has " + std::to_string(m.V.rows()) + " vertices; the rest mesh has " +
                                    std::to_string(in.rest.V.rows()) + " (an example is the rest mesh moved)" + mesh_at);
  if (m.F.rows() != in.rest.F.rows() || m.F != in.rest.F)
    throw InputError(spec.mesh, "the example's faces differ from the rest mesh's (an example must keep the rest "
                                "connectivity, face by face)" + mesh_at);
  ex.V = m.V;
  if (!spec.pose.empty()) {
    at_example_path(pose_at, [&] {
      const Eigen::MatrixXd rows = read_dmat(spec.pose);
      const int frames = pose_frame_count(rows, bones, spec.pose);
      if (frames != 1)
        throw InputError(spec.pose, "an example pose is one quaternion per bone (" + std::to_string(bones) +
                                        " rows); this file holds " + std::to_string(rows.rows()));
      std::vector<int> normalised;
      ex.quats = pose_frame(rows, bones, 0, &normalised, spec.pose);
      return 0;
    });
    ex.rotvecs.resize(bones, 3);
    for (int b = 0; b < bones; ++b) ex.rotvecs.row(b) = rotation_vector_from_quaternion(ex.quats[b]).transpose();
  } else {
    if (static_cast<int>(spec.rotations.rows()) != bones)
      throw JobError(job.file, where + "/pose", "gives " + std::to_string(spec.rotations.rows()) +
                                                    " rotation vectors; the skeleton has " + std::to_string(bones) + " bones");
    ex.rotvecs = spec.rotations * (M_PI / 180.0);  // the job gives degrees
    ex.quats = quaternions_from_rotation_vectors(ex.rotvecs);
  }
  if (ex.rotvecs.cwiseAbs().maxCoeff() < 1e-6)
    throw JobError(job.file, where + "/pose", "example " + std::to_string(index) +
                                                  " is posed at the rest pose (every bone rotation below 1e-6 rad); the "
                                                  "rest pose is already example 0, so this example adds nothing");
  check_example_faces(ex.V, in.rest.F, spec.mesh, mesh_at);
  return ex;
}

/// Every example loaded and checked, in job order: the checks `validate` shares with the stage.
std::vector<LoadedExample> load_examples(const Job& job, const SkeletalInputs& in) {
  if (job.skeletal.examples.empty())
    throw JobError(job.file, "/examples", "the context method needs at least one example");
  std::vector<LoadedExample> loaded;
  for (size_t i = 0; i < job.skeletal.examples.size(); ++i) loaded.push_back(load_example(job, i, in));
  return loaded;
}

Blob to_blob(const ContextAnchors& a) {
  Blob b;
  const int A = static_cast<int>(a.faces.size());
  Eigen::MatrixXi faces(A, 2);
  Eigen::MatrixXd err(A, 1);
  for (int i = 0; i < A; ++i) faces(i, 0) = a.faces[i], faces(i, 1) = a.kind[i], err(i, 0) = a.error[i];
  b.put("faces", faces);
  b.put("error", err);
  b.put("poses", a.poses);
  b.put("values", a.values);
  b.put("basis_offset", Eigen::MatrixXi(Eigen::Map<const Eigen::VectorXi>(a.bases.offset.data(), a.bases.offset.size())));
  b.put("basis_index", Eigen::MatrixXi(Eigen::Map<const Eigen::VectorXi>(a.bases.bone.data(), a.bases.bone.size())));
  b.put("basis_weight", Eigen::MatrixXd(Eigen::Map<const Eigen::VectorXd>(a.bases.weight.data(), a.bases.weight.size())));
  Eigen::MatrixXd stats(1, 6);
  stats << a.rotation_error, a.skew_error, a.rounds, a.field_error, a.stored_field_error, a.tolerance_met ? 1 : 0;
  b.put("stats", stats);
  return b;
}

// Why a loaded anchors entry does not fit this job (a valid checksum says nothing of that), or "":
// every index is used to address faces, anchors and encoded values, so each is bounded here.
std::string anchors_mismatch(const Blob& b, int faces, int examples, int bones) {
  for (const char* n : {"faces", "basis_offset", "basis_index"})
    if (std::string m = b.mismatch<Eigen::MatrixXi>(n, -1, -1); !m.empty()) return m;
  const int64_t A = b.rows("faces");
  if (A < 1 || A > faces) return "faces: " + std::to_string(A) + " anchors for " + std::to_string(faces) + " faces";
  if (std::string m = b.mismatch<Eigen::MatrixXi>("faces", A, 2); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("error", A, 1); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("poses", examples, 3 * bones); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("values", examples * A, kEncodedColumns); !m.empty()) return m;
  if (std::string m = b.mismatch<Eigen::MatrixXd>("stats", 1, 6); !m.empty()) return m;
  const Eigen::MatrixXi f = b.get_i("faces");
  for (Eigen::Index i = 0; i < A; ++i)
    if (f(i, 0) < 0 || f(i, 0) >= faces || (f(i, 1) != 's' && f(i, 1) != 'r' && f(i, 1) != 'k'))
      return "faces: row " + std::to_string(i) + " is not a face index and kind";
  const Eigen::MatrixXi off = b.get_i("basis_offset"), idx = b.get_i("basis_index");
  const int64_t n = idx.size();
  if (std::string m = b.mismatch<Eigen::MatrixXd>("basis_weight", n, 1); !m.empty()) return m;
  if (off.size() != faces + 1) return "basis_offset: " + std::to_string(off.size()) + " entries, expected " + std::to_string(faces + 1);
  if (off(0) != 0 || off(off.size() - 1) != n) return "basis_offset: does not span basis_index";
  for (Eigen::Index i = 1; i < off.size(); ++i)
    if (off(i) < off(i - 1)) return "basis_offset: decreasing at face " + std::to_string(i - 1);
  for (Eigen::Index i = 0; i < n; ++i)
    if (idx(i) < 0 || idx(i) >= A) return "basis_index: entry " + std::to_string(i) + " is not an anchor";
  return "";
}

ContextAnchors from_blob(const Blob& b) {
  ContextAnchors a;
  const Eigen::MatrixXi faces = b.get_i("faces");
  const Eigen::MatrixXd err = b.get_d("error");
  for (Eigen::Index i = 0; i < faces.rows(); ++i) {
    a.faces.push_back(faces(i, 0));
    a.kind.push_back(static_cast<char>(faces(i, 1)));
    a.error.push_back(err(i, 0));
  }
  a.poses = b.get_d("poses");
  a.examples = static_cast<int>(a.poses.rows());
  a.values = b.get_d("values");
  const Eigen::MatrixXi off = b.get_i("basis_offset"), idx = b.get_i("basis_index");
  const Eigen::MatrixXd w = b.get_d("basis_weight");
  a.bases.offset.assign(off.data(), off.data() + off.size());
  a.bases.bone.assign(idx.data(), idx.data() + idx.size());
  a.bases.weight.assign(w.data(), w.data() + w.size());
  const Eigen::MatrixXd stats = b.get_d("stats");
  a.rotation_error = stats(0, 0);
  a.skew_error = stats(0, 1);
  a.rounds = static_cast<int>(stats(0, 2));
  a.field_error = stats(0, 3);
  a.stored_field_error = stats(0, 4);
  a.tolerance_met = stats(0, 5) != 0;
  return a;
}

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

}  // namespace

int check_context_examples(const Job& job, const SkeletalInputs& in) {
  return static_cast<int>(load_examples(job, in).size());
}

int anchor_budget(const Job& job, int faces) {
  const SkeletalJob& s = job.skeletal;
  const long n = s.anchor_count > 0 ? s.anchor_count : std::lround(s.anchor_fraction * faces);
  return static_cast<int>(std::clamp<long>(n, 1, faces));
}

ContextAnchors context_anchors(const Job& job, const SkeletalPrecompute& pre, const SkeletalDeformer& rig,
                               StageCache& cache) {
  const SkeletalJob& s = job.skeletal;
  const std::vector<LoadedExample> loaded = load_examples(job, pre.in);
  const int faces = static_cast<int>(pre.in.rest.F.rows());
  const int budget = anchor_budget(job, faces);
  ContentHash key;
  key.add(std::string_view("context-anchors-4"));
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pre.in.handles.data(), sizeof(int) * pre.in.handles.size());
  key.add(static_cast<int64_t>(pre.in.skeleton.bone_count()));
  key.add(s.cutoff);
  key.add(static_cast<int64_t>(budget));
  key.add(s.anchor_tolerance);
  for (const LoadedExample& e : loaded) {
    key.add(e.V.data(), sizeof(double) * e.V.size());
    key.add(e.rotvecs.data(), sizeof(double) * e.rotvecs.size());
  }
  double ms = 0, select_ms = 0, select_cpu_ms = 0, fit_ms = 0, fit_rms_start = 0, fit_rms = 0;
  const Blob blob = cache.get_or_compute(kSkeletalAnchorsStage, key, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    ContextAnchors a;
    a.examples = static_cast<int>(loaded.size());
    const int bones = pre.in.skeleton.bone_count();
    a.poses.resize(a.examples, 3 * bones);
    std::vector<EncodedExample> enc;
    std::vector<BoneTransforms> example_transforms;
    std::vector<std::vector<Eigen::Matrix3d>> example_rotations;
    for (size_t i = 0; i < loaded.size(); ++i) {
      a.poses.row(static_cast<Eigen::Index>(i)) = pose_row(loaded[i].rotvecs);
      example_transforms.push_back(forward_kinematics(pre.in.skeleton, loaded[i].quats));
      example_rotations.push_back(rig.face_rotations(example_transforms.back()));
      enc.push_back(encode_example(pre.in.rest.V, loaded[i].V, pre.in.rest.F, example_rotations.back(),
                                   s.examples[i].mesh, example_path(job, i, "mesh")));
    }
    const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(pre.in.rest.F);
    const std::clock_t c0 = std::clock();
    const auto t1 = std::chrono::steady_clock::now();
    const AnchorSelection sel = select_anchors(L, dual_adjacency(pre.in.rest.F), enc, budget, s.anchor_tolerance);
    select_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
    select_cpu_ms = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC;
    a.faces = sel.faces;
    a.error = sel.error;
    a.kind = sel.kind;
    a.rotation_error = sel.final_rotation_error;
    a.skew_error = sel.final_skew_error;
    a.rounds = sel.rounds;
    a.field_error = sel.field_error;
    a.tolerance_met = sel.tolerance_met;
    const int A = static_cast<int>(a.faces.size());
    a.values.resize(static_cast<Eigen::Index>(a.examples) * A, kEncodedColumns);
    for (int j = 0; j < a.examples; ++j)
      for (int i = 0; i < A; ++i) a.values.row(static_cast<Eigen::Index>(j) * A + i) = enc[j].values.row(a.faces[i]);
    if (A == faces) {  // every face an anchor: u_i = delta (no solve, no truncation)
      a.bases.offset.assign(1, 0);
      std::vector<int> where(faces);
      for (int i = 0; i < A; ++i) where[a.faces[i]] = i;
      for (int f = 0; f < faces; ++f) {
        a.bases.bone.push_back(where[f]);
        a.bases.weight.push_back(1.0);
        a.bases.offset.push_back(f + 1);
      }
    } else {
      a.bases = harmonic_bases(L, a.faces, s.cutoff, kMaxBasisEntries);
      const Eigen::MatrixXd& V = pre.in.rest.V;
      const Eigen::MatrixXi& F = pre.in.rest.F;
      Eigen::VectorXd area(faces);
      for (int f = 0; f < faces; ++f) {
        const Eigen::Vector3d e1 = (V.row(F(f, 1)) - V.row(F(f, 0))).transpose();
        const Eigen::Vector3d e2 = (V.row(F(f, 2)) - V.row(F(f, 0))).transpose();
        area(f) = 0.5 * e1.cross(e2).norm();  // > 0: the rig refuses degenerate rest faces
      }
      a.values = fitted_anchor_values(a.bases, A, enc, area);
      // Then in vertex space, at each example's own pose (anchor_vertex_fit.hpp), from the field
      // fit (figures: docs/PERFORMANCE.md, "Context method"; history: its "fourth pass").
      const auto f0 = std::chrono::steady_clock::now();
      const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
      // The examples are independent: one task per group of them (the Poisson back-substitutions are
      // serial, so the tasks are what uses a second core), and a group's fits share each sweep of the
      // factor (up to 4, what bounds the fit). Each fit is the same bytes in any group, so the groups
      // may follow the thread count.
      std::vector<VertexFitResult> fits(a.examples);
      std::vector<Eigen::MatrixXd> starts(a.examples);
      for (int j = 0; j < a.examples; ++j) starts[j] = a.values.middleRows(static_cast<Eigen::Index>(j) * A, A);
      const int group = std::clamp((a.examples + thread_count() - 1) / thread_count(), 1, 4);
      const int groups = (a.examples + group - 1) / group;
      parallel_tasks(groups, [&](long g) {
        std::vector<VertexFitExample> batch;
        for (long j = g * group; j < std::min<long>(a.examples, (g + 1) * group); ++j)
          batch.push_back({&example_transforms[j], &example_rotations[j], &starts[j], &loaded[j].V});
        const std::vector<VertexFitResult> done = fit_anchor_values_to_vertices(rig, batch, a.bases);
        for (size_t k = 0; k < done.size(); ++k) fits[g * group + static_cast<long>(k)] = done[k];
      });
      for (int j = 0; j < a.examples; ++j) {
        const VertexFitResult& fit = fits[j];
        a.values.middleRows(static_cast<Eigen::Index>(j) * A, A) = fit.values;
        fit_rms_start = std::max(fit_rms_start, fit.start_rms / diagonal);
        fit_rms = std::max(fit_rms, fit.rms / diagonal);
        char line[200];
        std::snprintf(line, sizeof line, "anchors: example %d fitted in vertex space: RMS %.3g -> %.3g of the diagonal (%d steps)",
                      j, fit.start_rms / diagonal, fit.rms / diagonal, fit.steps);
        log_info(line);
      }
      fit_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
      std::vector<Eigen::MatrixXd> rec;
      for (int j = 0; j < a.examples; ++j)
        rec.push_back(reconstruct_from_bases(a.bases, a.values.middleRows(static_cast<Eigen::Index>(j) * A, A)));
      a.stored_field_error = relative_field_error(enc, rec);
    }
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return to_blob(a);
  }, [&](const Blob& b) {
    return anchors_mismatch(b, faces, static_cast<int>(loaded.size()), pre.in.skeleton.bone_count());
  });
  ContextAnchors a = from_blob(blob);
  char line[256];
  std::snprintf(line, sizeof line, "anchors: %zu of %d faces (%.2f%%), relative field error %.3g (stored, truncated bases: %.3g)",
                a.faces.size(), faces, 100.0 * double(a.faces.size()) / faces, a.field_error, a.stored_field_error);
  log_info(line);
  // On a cache hit as well: the job asked for an error the budget did not allow.
  if (s.anchor_tolerance > 0 && !a.tolerance_met)
    log_warning(job.file + ": /anchors/tolerance: " + std::to_string(a.faces.size()) + " anchors (the budget) reach a " +
                "relative field error of " + std::to_string(a.field_error) + ", above the tolerance " +
                std::to_string(s.anchor_tolerance) + "; raise the fraction or count to reach it");
  a.stage_ms = ms;
  a.select_ms = select_ms;
  a.select_cpu_ms = select_cpu_ms;
  a.fit_ms = fit_ms;
  a.fit_rms_start = fit_rms_start;
  a.fit_rms = fit_rms;
  return a;
}

void export_anchors(const Job& job, StageCache& cache, const std::string& path) {
  if (job.kind != "skeletal" || job.skeletal.method != "context")
    throw JobError(job.file, "/method", "export anchors: anchors belong to the context method (examples, thesis 2.4); "
                                        "this job's method is '" + (job.kind == "skeletal" ? job.skeletal.method : job.kind) + "'");
  const SkeletalPrecompute pre = skeletal_precompute(job, cache);
  const ContextAnchors a = context_anchors(job, pre, *skeletal_poisson_rig(pre, cache), cache);
  nlohmann::json j;
  j["faces"] = a.faces;
  j["error"] = a.error;
  std::vector<std::string> kinds;
  for (char k : a.kind) kinds.push_back(k == 's' ? "seed" : k == 'r' ? "rotation" : "skew");
  j["kind"] = kinds;
  j["face_count"] = pre.in.rest.F.rows();
  j["examples"] = a.examples;
  j["stored_scalars"] = 9L * a.examples * static_cast<long>(a.faces.size());
  j["rotation_error"] = a.rotation_error;
  j["skew_error"] = a.skew_error;
  j["field_error"] = a.field_error;
  j["stored_field_error"] = a.stored_field_error;
  if (job.skeletal.anchor_tolerance > 0) {
    j["tolerance"] = job.skeletal.anchor_tolerance;
    j["tolerance_met"] = a.tolerance_met;
  }
  j["error_units"] = "error: rotation anchors radians between reconstructed and true Q, skew anchors Frobenius norm "
                     "of S; field_error: relative RMS of the 9 encoded scalars over faces and examples (anchors.tolerance)";
  write_text_atomic(path, j.dump(1) + "\n");
}

}  // namespace deform
