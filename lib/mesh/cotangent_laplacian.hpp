#pragma once
// The cotangent Laplace-Beltrami operator of a triangle mesh (thesis eq. 2.1, [PP93]).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>

#include "mesh/tri_mesh.hpp"

namespace deform {

/// Relative area below which a face counts as degenerate: |e1 x e2| <= kDegenerateFace * |e1| |e2|,
/// i.e. the face's smallest angle is below about 1e-12 rad and its cotangent would exceed 1e12.
constexpr double kDegenerateFace = 1e-12;

/// Symmetric cotangent Laplacian, positive semi-definite sign convention (the FEM stiffness matrix
/// of piecewise-linear hat functions; libigl's `cotmatrix` is its negative):
///   L(i,j) = -(cot a_ij + cot b_ij) / 2 for an edge (i,j) with opposite angles a_ij, b_ij,
///   L(i,i) = -sum_j L(i,j).
/// Weights are NOT clamped: an obtuse angle gives a negative cotangent, as eq. 2.1 demands for the
/// Dirichlet energy to be exact on linear functions.
///
/// @param mesh    rest mesh, #V by 3 vertices and #F by 3 faces
/// @param source  name used in error messages (e.g. the mesh file), may be empty
/// @return        #V by #V sparse symmetric matrix; constants are in its null space
/// @throws InputError naming the first face whose area is zero to rounding (an infinite cotangent)
///         or whose vertex index is out of range
Eigen::SparseMatrix<double> cotangent_laplacian(const TriMesh& mesh, const std::string& source = {});

/// Throw InputError for the first degenerate face (zero area to rounding, repeated vertex, index
/// out of range, non-finite coordinate). Shared by every operator built from per-face geometry.
///
/// @param mesh    #V by 3 vertices, #F by 3 faces
/// @param source  name used in error messages, may be empty
void check_faces(const TriMesh& mesh, const std::string& source = {});

}  // namespace deform
