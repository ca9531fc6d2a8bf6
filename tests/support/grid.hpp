#pragma once
// Regular grid triangulations of a rectangle, the meshes with known answers most tests start from.
#include <Eigen/Core>

#include "mesh/tri_mesh.hpp"

namespace deform_test {

/// How each cell of a grid is cut in two.
enum class GridDiagonals {
  kParallel,     ///< every cell (a b d), (a d c): right triangles, every cotangent weight >= 0
  kCheckerboard  ///< the diagonal direction alternates like a checkerboard (no preferred direction)
};

/// Vertices of the grid of [0,w] x [0,h] with nx x ny cells.
///
/// @return  (nx+1)(ny+1) by 2; vertex (i, j) at row j (nx + 1) + i, at (w i / nx, h j / ny)
inline Eigen::MatrixXd grid_vertices(int nx, int ny, double w, double h) {
  Eigen::MatrixXd V((nx + 1) * (ny + 1), 2);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) V.row(j * (nx + 1) + i) << w * i / nx, h * j / ny;
  return V;
}

/// Triangles of the grid of grid_vertices, two per cell, counter-clockwise (the cell with corners
/// a = (i, j), b = (i+1, j), c = (i, j+1), d = (i+1, j+1) is cut along a-d or b-c).
///
/// @return  2 nx ny by 3, cell by cell in the order of the vertices
inline Eigen::MatrixXi grid_faces(int nx, int ny, GridDiagonals diagonals = GridDiagonals::kParallel) {
  Eigen::MatrixXi F(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if (diagonals == GridDiagonals::kParallel || (i + j) % 2 == 0) {
        F.row(f++) << a, b, d;
        F.row(f++) << a, d, c;
      } else {
        F.row(f++) << a, b, c;
        F.row(f++) << b, d, c;
      }
    }
  return F;
}

/// The grid as a mesh in the plane z = 0, cells cut along a-d (GridDiagonals::kParallel).
///
/// @param nx, ny  cells along x and y
/// @param w, h    size of the rectangle
inline deform::TriMesh grid_mesh(int nx, int ny, double w = 1, double h = 1) {
  deform::TriMesh m;
  const Eigen::MatrixXd V = grid_vertices(nx, ny, w, h);
  m.V.resize(V.rows(), 3);
  m.V << V, Eigen::VectorXd::Zero(V.rows());
  m.F = grid_faces(nx, ny);
  return m;
}

}  // namespace deform_test
