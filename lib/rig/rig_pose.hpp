#pragma once
// A rig's bone transforms at animation times (issue 16): T_b = G_b(t) * inverse_bind[b], in the rest
// mesh's space, so that the LBS of the asset weights is assimp's skinning and a pose equal to the
// bind gives identities. Methods that blend relative rotations also get each bone's rotation
// relative to its parent as an unwrapped rotation vector.
#include <Eigen/Geometry>
#include <vector>

#include "rig/rig_asset.hpp"

namespace deform {

/// Whether a linear part is a rotation to the precision of single-precision file data:
/// |L^T L - I| < 1e-5 entrywise (a scale within 1 +- 5e-6) and det L > 0.
///
/// @param L  3x3 linear part of a bone transform
bool orthonormal_to_single_precision(const Eigen::Matrix3d& L);

/// Bone transforms from the nodes' global transforms. A linear part orthonormal to single precision
/// (orthonormal_to_single_precision) is replaced by the rotation it encodes (its normalised
/// quaternion's matrix): the file's float rounding is not a stretch of the bone. Any other linear
/// part (a scale key, a unit conversion left in the bind) is kept as it is.
///
/// @param asset   the rig (#B bones)
/// @param global  #N global node transforms (node_globals)
/// @return        #B absolute bone transforms (a node-less bone: identity)
std::vector<Eigen::Affine3d> rig_bone_transforms(const RigAsset& asset, const std::vector<Eigen::Affine3d>& global);

/// Bone transforms of the file's static node hierarchy (no animation): identities when the file's
/// nodes are at its bind pose.
std::vector<Eigen::Affine3d> rig_static_pose(const RigAsset& asset);

/// Bone transforms at `seconds` into `animation`.
std::vector<Eigen::Affine3d> rig_pose_at(const RigAsset& asset, const RigAnimation& animation, double seconds);

/// Each bone's rotation relative to its parent's: q_b = R_parent^T R_b with R the rotation of the
/// polar decomposition of a transform's linear part (root bones: R_b), as rotation vectors.
///
/// @param asset     the rig
/// @param T         #B absolute bone transforms
/// @param previous  optional #B by 3 rotation vectors of the previous frame: each vector is the
///                  representative (angle + 2 pi k about its axis) nearest it, so a turn keeps growing
/// @return          #B by 3 rotation vectors (radians)
Eigen::MatrixXd relative_rotation_vectors(const RigAsset& asset, const std::vector<Eigen::Affine3d>& T,
                                          const Eigen::MatrixXd* previous = nullptr);

/// Sampled frames of an animation.
struct RigFrames {
  std::vector<std::vector<Eigen::Affine3d>> transforms;  ///< per frame, #B absolute bone transforms
  std::vector<Eigen::MatrixXd> relative_rotvecs;         ///< per frame, #B by 3, unwrapped along the frames
};

/// Sample `animation` at the given times, in order (the unwrapping follows them).
///
/// @param asset      the rig
/// @param animation  one of asset.animations
/// @param seconds    frame times in seconds (job frame n: (n - 1) / fps)
/// @throws InputError if a sampled transform is not finite (naming the bone and time)
RigFrames sample_rig_frames(const RigAsset& asset, const RigAnimation& animation, const std::vector<double>& seconds);

}  // namespace deform
