#pragma once
// The assimp side of read_rig: the scene's nodes and meshes in the orders rig_asset.hpp documents.
// Only lib/rig includes this header (it names assimp types).
#include <assimp/scene.h>
#include <string>
#include <unordered_map>
#include <vector>

#include "rig/rig_nodes.hpp"

namespace deform {

/// The scene's node tree flattened depth-first, and where each mesh and joint sits in it.
struct RigSceneIndex {
  RigNodes nodes;
  std::vector<const aiNode*> ai_node;             ///< #N the assimp node of each index
  std::vector<int> mesh_node;                     ///< per scene mesh: the first node showing it, -1 if none
  std::unordered_map<std::string, int> joint_node;  ///< skin bone name -> first node of that name
};

/// Flatten the scene's nodes and index its meshes and joints.
///
/// @param scene   an imported scene
/// @param source  the file, for messages
/// @throws InputError for a non-finite node transform
RigSceneIndex index_scene(const aiScene& scene, const std::string& source);

/// The nearest node at or above `node` that is a joint (its name is a skin bone's), or -1.
///
/// @param index  the scene index
/// @param node   a node index
int joint_ancestor(const RigSceneIndex& index, int node);

/// The scene meshes a rig is made of, in scene order: skinned meshes, and meshes hanging from a
/// joint node (rigid parts); with `name` only the meshes of that name.
///
/// @param scene   the scene
/// @param index   its index
/// @param name    "" or a mesh name
/// @param source  the file, for messages
/// @return        scene mesh indices, non-empty
/// @throws InputError when nothing is selected, listing the meshes that exist
std::vector<int> select_rig_meshes(const aiScene& scene, const RigSceneIndex& index, const std::string& name,
                                   const std::string& source);

/// Affine3d of an assimp matrix (row-major 4x4, column vectors).
Eigen::Affine3d to_affine(const aiMatrix4x4& m);

}  // namespace deform
