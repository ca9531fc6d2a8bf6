#pragma once
// The rest mesh of a rig: the selected meshes welded, placed and merged, with their weights
// (conventions in rig_asset.hpp). Only lib/rig includes this header.
#include <vector>

#include "rig/rig_asset.hpp"
#include "rig/rig_bones.hpp"
#include "rig/rig_scene.hpp"

namespace deform {

/// Fill out.rest, uv, corner_uv, part, part_names, source_vertex, weights (rows normalised),
/// unweighted_bones, repaired_vertices, dropped_faces and their warnings.
///
/// @param scene      the scene
/// @param ix         its index
/// @param meshes     selected scene meshes, in order
/// @param placement  per scene mesh, its rest placement P_m
/// @param bones      #B bones of the rig
/// @param out        the asset being built (source set)
/// @throws InputError for non-finite positions or weights, or a skinned mesh without any weight
void merge_rig_meshes(const aiScene& scene, const RigSceneIndex& ix, const std::vector<int>& meshes,
                      const std::vector<Eigen::Affine3d>& placement, const RigBoneSet& bones, RigAsset& out);

}  // namespace deform
