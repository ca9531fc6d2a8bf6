#pragma once
// Loading a skeletal job's inputs (rest mesh, skeleton, handles, poses) into library types, and the
// per-frame relative bone rotations the poses define.
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "job/job.hpp"
#include "mesh/tri_mesh.hpp"
#include "rig/rig_asset.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/skeleton.hpp"

namespace deform {

struct SkeletalInputs {
  TriMesh rest;
  Skeleton skeleton;
  Eigen::VectorXi handles;  ///< #V bone index or -1
  Eigen::MatrixXd pose_rows;  ///< DMAT poses: (#B * frames) by 4 quaternions; empty for keys
  int pose_frames = 0;        ///< frames in pose_rows
  std::vector<RotationKey> rotation_keys;  ///< rotation-vector keys, #B by 3 each, in radians (+ translations, scales)
  // A rig job (`"rig"`): the file's character and its chosen animation (skeletal_rig_inputs.hpp).
  std::shared_ptr<const RigAsset> rig;  ///< null for the classic inputs
  int rig_animation = -1;               ///< index into rig->animations
  double rig_fps = 24;                  ///< job frames per second
  int rig_frames = 0;                   ///< frames 1..rig_frames cover the animation
  int rig_attached_parts = 0;           ///< components without a handle attached to their dominant bone
};

/// The job's skeleton (TGF or inline joints). @throws JobError / InputError
Skeleton load_skeleton(const Job& job);

/// Everything a skeletal job reads. @throws JobError / InputError
SkeletalInputs load_skeletal_inputs(const Job& job);

/// Frame numbers defined by the poses: DMAT first_frame.. (+ramp or pose count), keys first..last.
std::vector<int> skeletal_frames(const Job& job, const Skeleton& skeleton, const Eigen::MatrixXd& pose_rows);

/// Relative per-bone rotations at `frame` (slerp ramp, DMAT row block, or unwrapped rotation-vector
/// keys, each key's segment in its interpolation mode).
/// @param warnings  out: messages about normalised quaternions
/// @param rotvecs   out (optional): for rotation-vector keys the #B by 3 unwrapped relative rotation
///                  vectors (radians), which let blending tell a full turn from none; left empty
///                  for quaternion poses
/// @param local     out (optional): the keys' local translations and scales at `frame` (#B by 3
///                  each, empty where the keys have none), for forward_kinematics
std::vector<Eigen::Quaterniond> frame_rotations(const Job& job, const SkeletalInputs& in, int frame,
                                                std::vector<std::string>* warnings,
                                                Eigen::MatrixXd* rotvecs = nullptr, BoneLocalTRS* local = nullptr);

}  // namespace deform
