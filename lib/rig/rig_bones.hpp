#pragma once
// The bones of a rig: which nodes are joints, their order, parents and bind frames, and the
// skeleton drawn through them (conventions in rig_asset.hpp). Only lib/rig includes this header.
#include <Eigen/Geometry>
#include <string>
#include <unordered_map>
#include <vector>

#include "rig/rig_scene.hpp"
#include "skinning/skeleton.hpp"

namespace deform {

struct RigBoneSet {
  std::vector<std::string> name;             ///< #B bone names
  std::vector<int> node;                     ///< #B joint node, -1 for a skin bone without a node
  std::vector<int> parent;                   ///< #B nearest ancestor bone, -1 for a root
  std::vector<Eigen::Affine3d> inverse_bind; ///< #B rest space -> bone frame
  std::unordered_map<std::string, int> index;  ///< name -> bone
};

/// The bones of the selected meshes: every skin bone they name and the joint each rigid part hangs
/// from, joint nodes in depth-first order, then node-less skin bones in order of appearance.
///
/// @param scene     the scene
/// @param ix        its index
/// @param meshes    selected scene meshes
/// @param placement per scene mesh, its rest placement P_m (static global transform of its node)
/// @param globals   #N static global node transforms
/// @param warnings  out: node-less bones, bind frames that differ between meshes
/// @param source    the file, for messages
/// @throws InputError for a non-finite or singular bind matrix
RigBoneSet collect_bones(const aiScene& scene, const RigSceneIndex& ix, const std::vector<int>& meshes,
                         const std::vector<Eigen::Affine3d>& placement, const std::vector<Eigen::Affine3d>& globals,
                         std::vector<std::string>& warnings, const std::string& source);

/// The skeleton through the bones' bind frames: joints 0..#B-1 the sources, #B..2#B-1 the targets.
///
/// @param bones    #B bones
/// @param ix       the scene index
/// @param globals  #N static global node transforms
/// @param diag     rest mesh bounding-box diagonal (length of a lone leaf bone's tip)
Skeleton rig_skeleton(const RigBoneSet& bones, const RigSceneIndex& ix, const std::vector<Eigen::Affine3d>& globals,
                      double diag);

}  // namespace deform
