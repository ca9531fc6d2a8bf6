#pragma once
// Skeleton topology and forward kinematics (thesis section 2.3.1: poses P = {R_1..R_K}).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mesh/tgf_io.hpp"

namespace deform {

/// A skeleton: joints at rest and bones between them, as read from TGF.
struct Skeleton {
  Eigen::MatrixXd joints;       ///< #J by 3 rest joint positions
  Eigen::MatrixXi bones;        ///< #B by 2 (source joint, target joint), 0-based
  Eigen::VectorXi bone_parent;  ///< #B parent bone (the bone ending at this bone's source joint), -1 for a root bone
  Eigen::VectorXi order;        ///< #B bones sorted so that every parent precedes its children
  int bone_count() const { return static_cast<int>(bones.rows()); }
};

/// Build a skeleton from TGF joints and bones, deriving each bone's parent.
///
/// @param joints  #J by 3 rest joint positions
/// @param bones   #B by 2 (source, target) joint indices, 0-based
/// @param source  name used in error messages (the TGF file), may be empty
/// @return        the skeleton with bone_parent and order filled
/// @throws InputError for a joint index out of range, a bone from a joint to itself, a joint that
///         two bones end at, or a cycle
Skeleton make_skeleton(const Eigen::MatrixXd& joints, const Eigen::MatrixXi& bones,
                       const std::string& source = {});

/// Build a skeleton from a TGF file's contents (read_tgf).
///
/// @param tgf     #J joints and #B (parent joint, child joint) bones
/// @param source  the TGF file, for error messages
Skeleton make_skeleton(const TgfSkeleton& tgf, const std::string& source = {});

/// Absolute transform of every bone: x -> linear * x + translation. Rigid for rotation-only poses;
/// `linear` may also carry scale or shear (thesis 2.3.2 allows arbitrary joint transforms), so read
/// it with `.linear()` -- an Affine3d's `.rotation()` runs a polar decomposition.
using BoneTransforms = std::vector<Eigen::Affine3d>;

/// Forward kinematics (libigl `forward_kinematics` convention): bone b rotates by its RELATIVE
/// rotation q_b about its rest source joint s_b, then follows its parent:
///   T_b = T_parent(b) * [translate(s_b) * q_b * translate(-s_b)],   T_root-parent = translate(t_root).
///
/// @param skeleton          #B bones
/// @param relative          #B unit quaternions, each relative to the parent bone
/// @param root_translation  translation applied to every root bone after its rotation (default 0)
/// @return                  #B absolute transforms; the identity pose gives #B identities
/// @throws InternalError if relative.size() != #B (the pose readers check what users give)
BoneTransforms forward_kinematics(const Skeleton& skeleton, const std::vector<Eigen::Quaterniond>& relative,
                                  const Eigen::Vector3d& root_translation = Eigen::Vector3d::Zero());

/// Bones at their posed positions: #B by 2 rows of (source, target) points after `transforms`,
/// for checking that a pose keeps bone lengths and joint connectivity.
///
/// @param skeleton    #B bones
/// @param transforms  #B absolute transforms
/// @return            2#B by 3: rows 2b and 2b+1 are bone b's transformed source and target joints
Eigen::MatrixXd posed_bone_endpoints(const Skeleton& skeleton, const BoneTransforms& transforms);

/// Number of frames in a stacked quaternion pose matrix (DMAT poses of FORMAT.md).
///
/// @param rows_xyzw  (#B * frames) by 4 quaternions [x y z w]
/// @param bones      #B
/// @param source     name used in error messages (the pose file), may be empty
/// @return           frames
/// @throws InputError if there are not 4 columns or the rows are not a positive multiple of #B
int pose_frame_count(const Eigen::MatrixXd& rows_xyzw, int bones, const std::string& source = {});

/// One frame of a stacked quaternion pose, validated and normalised.
///
/// @param rows_xyzw   (#B * frames) by 4 quaternions [x y z w]
/// @param bones       #B
/// @param frame       0-based frame index
/// @param normalised  out (optional): 0-based bone indices whose quaternion was not unit (to 1e-6)
///                    and was normalised, so the caller can warn
/// @param source      name used in error messages, may be empty
/// @return            #B unit quaternions (relative rotations)
/// @throws InputError for a wrong shape, a frame out of range, a zero or non-finite quaternion
std::vector<Eigen::Quaterniond> pose_frame(const Eigen::MatrixXd& rows_xyzw, int bones, int frame,
                                           std::vector<int>* normalised = nullptr,
                                           const std::string& source = {});

}  // namespace deform
