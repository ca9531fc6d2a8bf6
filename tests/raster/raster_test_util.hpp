#pragma once
// Helpers shared by the raster tests: scratch folder, skimage data, simple meshes.
#include <Eigen/Core>
#include <filesystem>
#include <string>

#include "raster/image.hpp"

namespace deform::test {

/// Folder of the Debian python3-skimage test images (read in place, never copied into the repo).
inline const std::string kSkimage = "/usr/lib/python3/dist-packages/skimage/data/";

/// A fresh scratch folder under the build tree.
inline std::string scratch_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(DEFORM_BINARY_DIR) / "test_raster_tmp" / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

/// Regular grid triangulation of the rectangle [0,w] x [0,h] with nx x ny cells, two triangles per
/// cell, the diagonal direction alternating like a checkerboard. V: (nx+1)(ny+1) x 2.
inline void grid_mesh(double w, double h, int nx, int ny, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize((nx + 1) * (ny + 1), 2);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) V.row(j * (nx + 1) + i) << w * i / nx, h * j / ny;
  F.resize(2 * nx * ny, 3);
  int f = 0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      if ((i + j) % 2 == 0) {
        F.row(f++) << a, b, d;
        F.row(f++) << a, d, c;
      } else {
        F.row(f++) << a, b, c;
        F.row(f++) << b, d, c;
      }
    }
}

inline Image constant_image(int w, int h, float r, float g, float b, float a) {
  Image img(w, h);
  for (int i = 0; i < w * h; ++i) {
    img.rgba[4 * i] = r, img.rgba[4 * i + 1] = g, img.rgba[4 * i + 2] = b, img.rgba[4 * i + 3] = a;
  }
  return img;
}

}  // namespace deform::test
