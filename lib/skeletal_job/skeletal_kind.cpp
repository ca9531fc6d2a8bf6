// Frames, inputs, stages and exports of a skeletal job (skeletal_kind.hpp).
#include "skeletal_job/skeletal_kind.hpp"

#include <cctype>
#include <cstring>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/ply_writer.hpp"
#include "mesh/write_mesh.hpp"
#include "preview/camera.hpp"
#include "preview/render_mesh.hpp"
#include "raster/png_file.hpp"
#include "skeletal_job/skeletal_inputs.hpp"
#include "skeletal_job/skeletal_methods.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "skeletal_job/skeletal_rig_inputs.hpp"
#include "skinning/skeleton.hpp"
#include "skinning/weight_colours.hpp"

namespace deform {

std::vector<int> skeletal_job_frames(const Job& job) {
  make_skeletal_method(job);  // its fields are read (and typos refused) even when only frames are listed
  if (!job.skeletal.rig.empty()) {
    SkeletalInputs in;
    load_rig_inputs(job, in);
    return rig_job_frames(in);
  }
  const Skeleton skeleton = load_skeleton(job);
  const Eigen::MatrixXd rows = job.skeletal.pose_dmat.empty() ? Eigen::MatrixXd() : read_dmat(job.skeletal.pose_dmat);
  return skeletal_frames(job, skeleton, rows);
}

SequenceLayout skeletal_sequence_layout(const Job& job) {
  SequenceLayout out;
  out.fps = job.fps;
  if (job.skeletal.rig.empty()) return out;
  SkeletalInputs in;
  load_rig_inputs(job, in);  // once for both answers
  if (!job.fps_given) out.fps = in.rig_fps;
  if (in.rig->corner_uv.rows() == 3 * in.rest.F.rows()) out.corner_uv = in.rig->corner_uv;
  return out;
}

std::pair<int, int> skeletal_frame_span(const Job& job) {
  const SkeletalJob& s = job.skeletal;
  if (!s.rig.empty()) {
    SkeletalInputs in;
    load_rig_inputs(job, in);
    return {1, in.rig_frames};
  }
  if (s.pose_dmat.empty()) return {s.keys.front().frame, s.keys.back().frame};
  const Skeleton skeleton = load_skeleton(job);
  const int count = s.pose_ramp > 0 ? s.pose_ramp : pose_frame_count(read_dmat(s.pose_dmat), skeleton.bone_count(), s.pose_dmat);
  return {s.first_frame, s.first_frame + count - 1};
}

std::vector<std::string> skeletal_input_files(const Job& job) {
  const SkeletalJob& s = job.skeletal;
  std::vector<std::string> files;
  for (const std::string& f : {s.rig, s.rest, s.skeleton, s.handles, s.pose_dmat})
    if (!f.empty()) files.push_back(f);
  for (const std::string& f : make_skeletal_method(job)->input_files()) files.push_back(f);
  return files;
}

bool skeletal_has_anchors_stage(const Job& job) { return make_skeletal_method(job)->has_anchors_stage(); }

namespace {

bool ends_with(const std::string& path, const char* extension) {
  const size_t n = std::strlen(extension);
  std::string e = path.size() >= n ? path.substr(path.size() - n) : path;
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == extension;
}

bool ends_with_ply(const std::string& path) { return ends_with(path, ".ply"); }
bool ends_with_png(const std::string& path) { return ends_with(path, ".png"); }

/// The rest mesh's influence fields as a picture (seen broadside: broadside_view, docs/DESIGN.md 5.8; 1024
/// pixels square, Gouraud shaded): every bone at once coloured as thesis Fig. 2.1 (the PLY's colours),
/// or one bone's weight in viridis over [0, 1] with its colour bar.
void write_weights_png(const Job& job, const SkeletalPrecompute& pre, int bone, const std::string& path) {
  const Eigen::MatrixXd& W = pre.fields->W;
  if (bone >= W.cols())
    throw JobError(job.file, "", "--bone " + std::to_string(bone) + ": the skeleton has " + std::to_string(W.cols()) +
                                     " bones (0.." + std::to_string(W.cols() - 1) + ")");
  const TriMesh& rest = pre.in.rest;
  const Eigen::Vector3d lo = rest.V.colwise().minCoeff(), hi = rest.V.colwise().maxCoeff();
  const Camera camera = frame_box(lo, hi, 1024, 1024, broadside_view(lo, hi));
  PreviewOptions options;
  if (bone >= 0) {
    options.scalar_min = 0;
    options.scalar_max = 1;
    const Eigen::VectorXd w = W.col(bone);
    return write_png(path, render_mesh(rest, camera, options, &w));
  }
  const Eigen::MatrixXf colours = weight_colours(W, -1).cast<float>() / 255.0f;
  options.vertex_colours = &colours;
  write_png(path, render_mesh(rest, camera, options));
}

/// The rest mesh coloured by its weights (weight_colours), the weights as float properties
/// (`weight` for one bone, `weight_0` .. `weight_<B-1>` for all).
void write_weights_ply(const Job& job, const SkeletalPrecompute& pre, int bone, const std::string& path) {
  const Eigen::MatrixXd& W = pre.fields->W;
  if (bone >= W.cols())
    throw JobError(job.file, "", "--bone " + std::to_string(bone) + ": the skeleton has " + std::to_string(W.cols()) +
                                     " bones (0.." + std::to_string(W.cols() - 1) + ")");
  std::vector<PlyScalar> scalars;
  if (bone >= 0) {
    scalars.push_back({"weight", W.col(bone)});
  } else {
    for (Eigen::Index b = 0; b < W.cols(); ++b) scalars.push_back({"weight_" + std::to_string(b), W.col(b)});
  }
  const std::string what = bone >= 0 ? "viridis of the weight of bone " + std::to_string(bone)
                                     : "sum over bones b of w_b * index colour of b (thesis Fig. 2.1)";
  write_coloured_ply(path, pre.in.rest.V, pre.in.rest.F, weight_colours(W, bone), scalars,
                     {"deform export weights: vertex colours = " + what});
}

}  // namespace

void export_skeletal_weights(const Job& job, StageCache& cache, const ExportRequest& request) {
  if (!ends_with_ply(request.path) && !ends_with_png(request.path)) {
    if (request.bone >= 0)
      throw JobError(job.file, "", "--bone colours a PLY or PNG: give -o a .ply or .png file (" + request.path +
                                       " is written as DMAT)");
    return write_dmat(request.path, skeletal_precompute(job, cache).fields->W);
  }
  const SkeletalPrecompute pre = skeletal_precompute(job, cache);
  if (pre.fields->W.rows() != pre.in.rest.V.rows())
    throw InternalError("export_skeletal_weights", "weights of " + std::to_string(pre.fields->W.rows()) +
                                                       " vertices for a mesh of " + std::to_string(pre.in.rest.V.rows()));
  if (ends_with_png(request.path)) return write_weights_png(job, pre, request.bone, request.path);
  write_weights_ply(job, pre, request.bone, request.path);
}

void export_skeletal_rest(const Job& job, StageCache& cache, const ExportRequest& request) {
  (void)cache;
  const SkeletalInputs in = load_skeletal_inputs(job);
  write_mesh(request.path, in.rest.V, in.rest.F);
}

void export_skeletal_anchors(const Job& job, StageCache& cache, const ExportRequest& request) {
  const auto method = make_skeletal_method(job);
  if (!method->has_anchors_stage())
    throw JobError(job.file, "/method", "export anchors: method '" + job.skeletal.method +
                                            "' has no anchors stage (anchors hold the examples of a method that "
                                            "blends them, thesis 2.4)");
  const SkeletalPrecompute pre = skeletal_precompute(job, cache);
  method->export_anchors(pre, cache, request.path);
}

PreviewScene skeletal_preview_scene(const Job& job) {
  const SkeletalInputs in = load_skeletal_inputs(job);
  PreviewScene scene;
  scene.V = in.rest.V;
  scene.F = in.rest.F;
  return scene;
}

Eigen::VectorXd skeletal_influence_values(const Job& job, StageCache& cache, const std::string& bone) {
  const SkeletalPrecompute pre = skeletal_precompute(job, cache);
  const Eigen::MatrixXd& W = pre.fields->W;
  size_t used = 0;
  long b = -1;
  try {
    b = std::stol(bone, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != bone.size() || b < 0 || b >= W.cols())
    throw InputError("", "--colour-by influence:" + bone + ": name a bone index 0.." + std::to_string(W.cols() - 1) +
                             " (the skeleton has " + std::to_string(W.cols()) + " bones)");
  return W.col(b);
}

}  // namespace deform
