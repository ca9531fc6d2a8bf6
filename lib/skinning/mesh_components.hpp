#pragma once
// Connected components of a mesh's vertices: each one needs its own boundary condition, since the
// Laplacian's null space holds one constant per component.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace deform {

/// Vertex connected components through faces (an unreferenced vertex is its own component).
///
/// @param F         #F by 3 vertex indices
/// @param vertices  #V
/// @return          #V component ids, 0..C-1 numbered by their smallest vertex
Eigen::VectorXi vertex_components(const Eigen::MatrixXi& F, int vertices);

/// The vertex components with what an error message says about each one.
struct ComponentTable {
  Eigen::VectorXi id;      ///< #V component of each vertex (vertex_components)
  std::vector<int> first;  ///< #C smallest vertex of each component
  std::vector<int> size;   ///< #C vertex count of each component

  int count() const { return static_cast<int>(size.size()); }

  /// "connected component c of the mesh (n vertices, first vertex v)", the subject of the
  /// messages that refuse a component.
  ///
  /// @param c  component in [0, count())
  std::string describe(int c) const;
};

/// vertex_components, with each component's first vertex and size.
///
/// @param F         #F by 3 vertex indices
/// @param vertices  #V
/// @return          the table
ComponentTable component_table(const Eigen::MatrixXi& F, int vertices);

}  // namespace deform
