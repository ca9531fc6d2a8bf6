#include "planar/grid_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace deform {

double grid_mesh_points(double width, double height, double spacing) {
  return (std::ceil(width / spacing) + 1) * (std::ceil(height / spacing) + 1);
}

PlanarMesh grid_mesh(double width, double height, double spacing) {
  if (!(width > 0) || !(height > 0) || !(spacing > 0) || !(grid_mesh_points(width, height, spacing) <= 2e7))
    throw InternalError("grid_mesh", "bad grid: " + std::to_string(width) + " x " + std::to_string(height) +
                                         " at spacing " + std::to_string(spacing));
  const int nx = static_cast<int>(std::ceil(width / spacing)), ny = static_cast<int>(std::ceil(height / spacing));
  const int cols = nx + 1;
  PlanarMesh m;
  m.z.resize(static_cast<Eigen::Index>(cols) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      m.z[static_cast<Eigen::Index>(j) * cols + i] = {std::min(i * spacing, width), std::min(j * spacing, height)};
  m.F.resize(2 * static_cast<Eigen::Index>(nx) * ny, 3);
  Eigen::Index f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * cols + i, b = a + 1, c = a + cols + 1, d = a + cols;  // (x0,y0) (x1,y0) (x1,y1) (x0,y1)
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    }
  return m;
}

}  // namespace deform
