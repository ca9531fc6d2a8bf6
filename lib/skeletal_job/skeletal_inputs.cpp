#include "skeletal_job/skeletal_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/tgf_io.hpp"
#include "skeletal_job/skeletal_rig_inputs.hpp"
#include "skinning/handles.hpp"

namespace deform {

Skeleton load_skeleton(const Job& job) {
  const SkeletalJob& s = job.skeletal;
  if (!s.skeleton.empty()) {
    const TgfSkeleton tgf = read_tgf(s.skeleton);
    return make_skeleton(tgf.joints, tgf.bones, s.skeleton);
  }
  // Inline joints: one bone per joint with a parent, from the parent joint to the joint, in joint order.
  Eigen::MatrixXd joints(static_cast<Eigen::Index>(s.joints.size()), 3);
  std::vector<std::pair<int, int>> edges;
  for (size_t j = 0; j < s.joints.size(); ++j) {
    joints.row(static_cast<Eigen::Index>(j)) = s.joints[j].position.transpose();
    if (s.joints[j].parent >= 0) edges.emplace_back(s.joints[j].parent, static_cast<int>(j));
  }
  Eigen::MatrixXi bones(static_cast<Eigen::Index>(edges.size()), 2);
  for (size_t b = 0; b < edges.size(); ++b) bones.row(static_cast<Eigen::Index>(b)) << edges[b].first, edges[b].second;
  return make_skeleton(joints, bones, job.file + ": /skeleton/joints");
}

namespace {

std::vector<HandleSelector> to_selectors(const Job& job) {
  std::vector<HandleSelector> out;
  for (const SelectorSpec& spec : job.skeletal.selectors) {
    HandleSelector h;
    h.bone = spec.bone;
    h.shape = spec.shape == "sphere" ? HandleSelector::Shape::kSphere : HandleSelector::Shape::kBox;
    h.centre = spec.center;
    h.radius = spec.radius;
    h.min = spec.min;
    h.max = spec.max;
    out.push_back(h);
  }
  return out;
}

}  // namespace

std::vector<int> skeletal_frames(const Job& job, const Skeleton& skeleton, const Eigen::MatrixXd& pose_rows) {
  const SkeletalJob& s = job.skeletal;
  std::vector<int> frames;
  if (!s.pose_dmat.empty()) {
    const int count = s.pose_ramp > 0 ? s.pose_ramp : pose_frame_count(pose_rows, skeleton.bone_count(), s.pose_dmat);
    // The last frame must be an int too (first_frame 2147483647 overflowed: the sanitizer build found it).
    if (count > 0 && int64_t(s.first_frame) + count - 1 > std::numeric_limits<int>::max())
      throw JobError(job.file, "/poses/first_frame", "frame " + std::to_string(s.first_frame) + " plus " +
                                                         std::to_string(count) + " poses runs past frame " +
                                                         std::to_string(std::numeric_limits<int>::max()));
    for (int i = 0; i < count; ++i) frames.push_back(s.first_frame + i);
  } else {
    for (int64_t f = s.keys.front().frame; f <= s.keys.back().frame; ++f) frames.push_back(static_cast<int>(f));
  }
  return frames;
}

namespace {

void check_bone(const Job& job, const PoseKey& k, int bone, int bones, const char* field = "") {
  if (bone >= bones)
    throw JobError(job.file, k.json_path + field, "names bone " + std::to_string(bone) + "; the skeleton has " +
                                              std::to_string(bones) + " bones (0.." + std::to_string(bones - 1) + ")");
}

/// The job's keys as #B by 3 channels: rotation vectors in radians, translations and scales in every
/// key when any key has them (bones and keys not naming them: 0 and 1), each key's segment mode.
std::vector<RotationKey> rotation_keys(const Job& job, int bones) {
  const SkeletalJob& s = job.skeletal;
  bool any_t = false, any_s = false;
  for (const PoseKey& k : s.keys) any_t = any_t || !k.translations.empty(), any_s = any_s || !k.scales.empty();
  std::vector<RotationKey> out;
  for (const PoseKey& k : s.keys) {
    RotationKey rk;
    rk.frame = k.frame;
    rk.interpolation = k.has_interpolation ? k.interpolation : s.interpolation;
    rk.rotvec = Eigen::MatrixXd::Zero(bones, 3);
    for (size_t i = 0; i < k.bones.size(); ++i) {
      check_bone(job, k, k.bones[i], bones);
      rk.rotvec.row(k.bones[i]) = k.rotations[i].transpose() * (kPi / 180.0);  // the job gives degrees
    }
    if (any_t) rk.translation = Eigen::MatrixXd::Zero(bones, 3);
    for (size_t i = 0; i < k.translation_bones.size(); ++i) {
      check_bone(job, k, k.translation_bones[i], bones, "/translations");
      rk.translation.row(k.translation_bones[i]) = k.translations[i].transpose();
    }
    if (any_s) rk.scale = Eigen::MatrixXd::Ones(bones, 3);
    for (size_t i = 0; i < k.scale_bones.size(); ++i) {
      check_bone(job, k, k.scale_bones[i], bones, "/scales");
      rk.scale.row(k.scale_bones[i]) = k.scales[i].transpose();
    }
    out.push_back(std::move(rk));
  }
  return out;
}

}  // namespace

SkeletalInputs load_skeletal_inputs(const Job& job) {
  const SkeletalJob& s = job.skeletal;
  SkeletalInputs in;
  if (!s.rig.empty()) {
    load_rig_inputs(job, in);
    return in;
  }
  in.skeleton = load_skeleton(job);
  const int bones = in.skeleton.bone_count();
  MeshReadOptions opt;
  opt.repair = s.repair;
  MeshRepair repair;
  opt.repair_log = &repair;
  in.rest = read_mesh(s.rest, opt);
  const int nv = static_cast<int>(in.rest.V.rows());
  if (!s.handles.empty()) {
    // A handle file numbers the vertices of the file; repair may have removed some: follow the renumbering.
    const bool renumbered = s.repair && repair.removed_vertices > 0;
    const int file_vertices = renumbered ? nv + static_cast<int>(repair.removed_vertices) : nv;
    const Eigen::VectorXi per_file = handles_from_values(read_dmat(s.handles), file_vertices, bones, s.handles);
    in.handles = renumbered ? Eigen::VectorXi(per_file(repair.kept_vertices)) : per_file;
  } else {
    in.handles = handles_from_selectors(in.rest.V, to_selectors(job), bones, job.file + ": /handles");
  }
  if (!s.pose_dmat.empty()) {
    in.pose_rows = read_dmat(s.pose_dmat);
    in.pose_frames = pose_frame_count(in.pose_rows, bones, s.pose_dmat);
    if (s.pose_ramp > 0 && in.pose_frames != 1)
      throw JobError(job.file, "/poses/ramp", "a ramp needs a DMAT with one pose; " + s.pose_dmat + " holds " +
                                                  std::to_string(in.pose_frames));
  } else {
    in.rotation_keys = rotation_keys(job, bones);
  }
  return in;
}

std::vector<Eigen::Quaterniond> frame_rotations(const Job& job, const SkeletalInputs& in, int frame,
                                                std::vector<std::string>* warnings, Eigen::MatrixXd* rotvecs,
                                                BoneLocalTRS* local) {
  const SkeletalJob& s = job.skeletal;
  const int bones = in.skeleton.bone_count();
  if (!s.pose_dmat.empty()) {
    std::vector<int> normalised;
    if (s.pose_ramp > 0) {
      // FORMAT.md: a sequence to a single target pose is a slerp from the identity.
      const auto target = pose_frame(in.pose_rows, bones, 0, &normalised, s.pose_dmat);
      const double t = s.pose_ramp == 1 ? 1.0 : double(frame - s.first_frame) / (s.pose_ramp - 1);
      std::vector<Eigen::Quaterniond> q(target.size());
      for (size_t b = 0; b < q.size(); ++b) q[b] = Eigen::Quaterniond::Identity().slerp(std::clamp(t, 0.0, 1.0), target[b]);
      if (warnings && !normalised.empty()) warnings->push_back("non-unit quaternions normalised in " + s.pose_dmat);
      return q;
    }
    const int index = frame - s.first_frame;
    if (index < 0 || index >= in.pose_frames)
      throw InputError(s.pose_dmat, "has no pose for frame " + std::to_string(frame) + " (frames " +
                                        std::to_string(s.first_frame) + ".." +
                                        std::to_string(s.first_frame + in.pose_frames - 1) + ")");
    auto q = pose_frame(in.pose_rows, bones, index, &normalised, s.pose_dmat);
    if (warnings && !normalised.empty())
      warnings->push_back(std::to_string(normalised.size()) + " non-unit quaternions normalised (frame " +
                          std::to_string(frame) + ")");
    return q;
  }
  KeyedPose p = interpolate_pose_keys(in.rotation_keys, frame);
  if (rotvecs) *rotvecs = p.rotvec;
  if (local) {
    local->translations = std::move(p.translation);
    local->scales = std::move(p.scale);
  }
  return quaternions_from_rotation_vectors(p.rotvec);
}

}  // namespace deform
