// A skeletal job's inputs from a rig file (skeletal_rig_inputs.hpp).
#include "skeletal_job/skeletal_rig_inputs.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "rig/rig_pose.hpp"
#include "skinning/handles.hpp"
#include "skinning/mesh_components.hpp"

namespace deform {

Eigen::VectorXi handles_from_weights(const Eigen::SparseMatrix<double, Eigen::RowMajor>& weights, double fraction) {
  using Row = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(weights.cols());
  for (Eigen::Index v = 0; v < weights.outerSize(); ++v)
    for (Row it(weights, v); it; ++it) peak(it.col()) = std::max(peak(it.col()), it.value());
  Eigen::VectorXi h = Eigen::VectorXi::Constant(weights.rows(), -1);
  for (Eigen::Index v = 0; v < weights.outerSize(); ++v) {
    int top = -1;
    double most = 0;
    for (Row it(weights, v); it; ++it)
      if (it.value() > most) top = static_cast<int>(it.col()), most = it.value();  // ties: the lowest bone
    if (top >= 0 && most >= fraction * peak(top)) h(v) = top;
  }
  return h;
}

int attach_unhandled_components(const Eigen::MatrixXi& F, const Eigen::SparseMatrix<double, Eigen::RowMajor>& weights,
                                Eigen::VectorXi& handles) {
  const int nv = static_cast<int>(handles.size());
  const ComponentTable parts = component_table(F, nv);
  std::vector<char> handled(static_cast<size_t>(parts.count()), 0);
  for (int v = 0; v < nv; ++v)
    if (handles(v) >= 0) handled[static_cast<size_t>(parts.id(v))] = 1;
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(parts.count(), weights.cols());
  for (Eigen::Index v = 0; v < weights.outerSize(); ++v)
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(weights, v); it; ++it) sums(parts.id(v), it.col()) += it.value();
  int attached = 0;
  for (int c = 0; c < parts.count(); ++c) {
    if (handled[static_cast<size_t>(c)]) continue;
    Eigen::Index bone = 0;
    sums.row(c).maxCoeff(&bone);  // ties: the lowest bone index
    for (int v = 0; v < nv; ++v)
      if (parts.id(v) == c) handles(v) = static_cast<int>(bone);
    ++attached;
  }
  return attached;
}

void load_rig_inputs(const Job& job, SkeletalInputs& in) {
  const SkeletalJob& s = job.skeletal;
  RigImportOptions opt;
  opt.mesh = s.rig_mesh;
  auto rig = std::make_shared<RigAsset>(read_rig(s.rig, opt));
  in.rest = rig->rest;
  in.skeleton = rig->skeleton;
  const int bones = in.skeleton.bone_count();
  if (!s.handles.empty()) {
    in.handles = handles_from_values(read_dmat(s.handles), static_cast<int>(in.rest.V.rows()), bones, s.handles);
  } else if (!s.selectors.empty()) {
    std::vector<HandleSelector> sel;
    for (const SelectorSpec& spec : s.selectors) {
      HandleSelector h;
      h.bone = spec.bone;
      h.shape = spec.shape == "sphere" ? HandleSelector::Shape::kSphere : HandleSelector::Shape::kBox;
      h.centre = spec.center, h.radius = spec.radius, h.min = spec.min, h.max = spec.max;
      sel.push_back(h);
    }
    in.handles = handles_from_selectors(in.rest.V, sel, bones, job.file + ": /handles");
  } else {
    in.handles = handles_from_weights(rig->weights, 0.9);
  }
  in.rig_attached_parts = attach_unhandled_components(in.rest.F, rig->weights, in.handles);
  in.rig_animation = choose_animation(rig->animations, s.animation, s.rig);
  const RigAnimation& an = rig->animations[static_cast<size_t>(in.rig_animation)];
  in.rig_fps = job.fps_given ? job.fps : an.frame_rate > 0 ? an.frame_rate : 24.0;
  in.rig_frames = animation_frame_count(an, in.rig_fps, s.rig);
  in.rig = std::move(rig);
}

std::vector<int> rig_job_frames(const SkeletalInputs& in) {
  std::vector<int> frames(static_cast<size_t>(in.rig_frames));
  for (int i = 0; i < in.rig_frames; ++i) frames[static_cast<size_t>(i)] = i + 1;
  return frames;
}

std::vector<Eigen::Affine3d> rig_frame_transforms(const SkeletalInputs& in, int frame) {
  const RigAnimation& an = in.rig->animations[static_cast<size_t>(in.rig_animation)];
  const double t = (frame - 1) / in.rig_fps;
  std::vector<Eigen::Affine3d> T = rig_pose_at(*in.rig, an, t);
  for (size_t b = 0; b < T.size(); ++b)
    if (!T[b].matrix().allFinite())
      throw InputError(in.rig->source, "animation '" + an.name + "' gives bone '" + in.rig->bone_names[b] +
                                           "' a transform that is not finite at frame " + std::to_string(frame));
  return T;
}

}  // namespace deform
