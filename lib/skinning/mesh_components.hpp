#pragma once
// Connected components of a mesh's vertices: each one needs its own boundary condition, since the
// Laplacian's null space holds one constant per component.
#include <Eigen/Core>

namespace deform {

/// Vertex connected components through faces (an unreferenced vertex is its own component).
///
/// @param F         #F by 3 vertex indices
/// @param vertices  #V
/// @return          #V component ids, 0..C-1 numbered by their smallest vertex
Eigen::VectorXi vertex_components(const Eigen::MatrixXi& F, int vertices);

}  // namespace deform
