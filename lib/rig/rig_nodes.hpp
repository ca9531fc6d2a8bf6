#pragma once
// The node hierarchy of a rig file, flattened: what the animation of a rig moves. Pure data (no
// assimp types), so that an imported rig can be kept, cached and sampled without the importer.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace deform {

/// The scene's nodes in depth-first order (every parent precedes its children).
struct RigNodes {
  std::vector<std::string> name;        ///< #N node names as in the file (may repeat)
  std::vector<int> parent;              ///< #N parent node, -1 for the root
  std::vector<Eigen::Affine3d> local;   ///< #N static local transforms (the file's node transforms)
  int size() const { return static_cast<int>(name.size()); }
};

/// Global transforms of every node from their local transforms: G_n = G_parent(n) * L_n.
///
/// @param nodes  #N nodes (parents first)
/// @param local  #N local transforms (nodes.local for the static pose, or sampled ones)
/// @return       #N global transforms
/// @throws InternalError if local.size() != #N
std::vector<Eigen::Affine3d> node_globals(const RigNodes& nodes, const std::vector<Eigen::Affine3d>& local);

/// The first node named `name`, or -1.
///
/// @param nodes  #N nodes
/// @param name   a node name
int find_node(const RigNodes& nodes, const std::string& name);

}  // namespace deform
