#pragma once
// A skinned character read from a rig file through assimp (issue 16, "Rig import").
//
// Conventions (docs/DESIGN.md, section "Rig import"):
// - Space: the file's scene space as assimp gives it (no axis or unit conversion; Blender's importers
//   turn Y-up into Z-up and may rescale, so a comparison matches vertices by rest position).
// - Rest mesh: every selected mesh placed by its node's static global transform P_m. A mesh is
//   selected when it has bones (skinned), or when its node lies under a bone node (a rigid part such
//   as an eye parented to the head: it gets weight 1 on that bone); `RigImportOptions::mesh` keeps
//   only the meshes of that name (assimp splits a mesh by material into meshes of one name).
// - Vertex order: meshes in the scene's order (aiScene::mMeshes), and within a mesh its vertices in
//   assimp's order after aiProcess_Triangulate, welded: assimp gives each face corner its own vertex
//   (FBX, .x), which would cut the surface into loose triangles, so corners of one mesh at bitwise
//   equal positions become one vertex, numbered by first occurrence. Meshes are never welded to
//   each other (they are the parts). aiProcess_JoinIdenticalVertices is NOT used (its order is its
//   own). Faces that welding makes degenerate, and point / line primitives, are dropped (counted).
// - Texture coordinates: channel 0, per welded vertex from its first corner (seams take one side),
//   and per face corner in `corner_uv` for exporters that keep seams.
// - Skeleton: one bone per joint node (the nodes the meshes' aiBones name), in the node hierarchy's
//   depth-first order (parents first); bone b's source joint is the origin of its bind frame, its
//   target the bind position of its first child joint node, else of its first child node (FBX
//   "_end" nodes), else the source extended by half the parent bone along the parent's direction
//   (5% of the rest diagonal along the bind frame's y axis for a lone root). Bone parents are the
//   nearest ancestor joint nodes; joints 0..#B-1 are the sources and #B..2#B-1 the targets.
// - Bind: inverse_bind[b] = aiBone::mOffsetMatrix * P_m^{-1} maps rest space to bone b's frame;
//   a posed bone's transform is G_b(t) * inverse_bind[b] (G_b: the node's global transform), so the
//   LBS of the asset weights reproduces assimp's skinning sum_b w_b G_b Offset_b v_mesh.
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "mesh/tri_mesh.hpp"
#include "rig/rig_animation.hpp"
#include "rig/rig_nodes.hpp"
#include "skinning/skeleton.hpp"

namespace deform {

/// What to take from a rig file.
struct RigImportOptions {
  std::string mesh;  ///< empty: every selected mesh merged; else only the meshes of this name
};

/// A rig file's character at its bind pose, with its animations.
struct RigAsset {
  std::string source;                   ///< the file, for messages
  TriMesh rest;                         ///< #V by 3 positions, #F by 3 triangles (see the order above)
  Eigen::MatrixXd uv;                   ///< #V by 2 texture coordinates, or 0 by 2 without any
  Eigen::MatrixXd corner_uv;            ///< 3#F by 2 per face corner (row 3f + c), or 0 by 2
  Eigen::VectorXi part;                 ///< #V index into part_names: the mesh a vertex comes from
  std::vector<std::string> part_names;  ///< the selected meshes' names, in order
  std::vector<int> part_mesh;           ///< the selected meshes' indices in the file (aiScene::mMeshes)
  std::vector<Eigen::VectorXi> source_vertex;  ///< per part: assimp vertex -> welded vertex (global index)
  Skeleton skeleton;                    ///< #B bones (joints as above)
  std::vector<std::string> bone_names;  ///< #B joint node names
  std::vector<int> bone_node;           ///< #B node index, -1 for a skin bone without a node (held at bind)
  std::vector<Eigen::Affine3d> inverse_bind;  ///< #B rest space -> bone frame at bind
  Eigen::SparseMatrix<double, Eigen::RowMajor> weights;  ///< #V by #B, rows sum to 1
  std::vector<int> unweighted_bones;    ///< bones no vertex has a positive weight on
  int repaired_vertices = 0;            ///< skinned vertices without weight, given their nearest weighted vertex's row
  int dropped_faces = 0;                ///< degenerate after welding, or not triangles
  std::vector<std::string> warnings;    ///< repairs and approximations, for the job report
  RigNodes nodes;                       ///< the node hierarchy
  std::vector<RigAnimation> animations; ///< the file's animations
  int bone_count() const { return skeleton.bone_count(); }
};

/// Read a rig file (any format assimp reads).
///
/// @param path     the file
/// @param options  mesh selection
/// @return         the asset
/// @throws InputError naming the file: assimp cannot read it (with assimp's message), no skinned mesh
///         (the meshes that exist are listed), no mesh of the chosen name (the names are listed),
///         non-finite positions, weights, bind matrices or keys
RigAsset read_rig(const std::string& path, const RigImportOptions& options = {});

}  // namespace deform
