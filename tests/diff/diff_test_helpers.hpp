#pragma once
// Scratch folders and synthetic meshes/images with known differences for the diff tests.
#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../mesh/test_helpers.hpp"

#include "mesh/tri_mesh.hpp"

namespace deform_test {

/// A flat n x n grid of unit squares in the plane z = 0, two triangles per square
/// (v00 v10 v11) and (v00 v11 v01), vertex (i, j) at index j * (n + 1) + i.
inline deform::TriMesh grid_mesh(int n) {
  deform::TriMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.V.row(j * (n + 1) + i) << i, j, 0;
  m.F.resize(2 * n * n, 3);
  int f = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v00 = j * (n + 1) + i, v10 = v00 + 1, v01 = v00 + n + 1, v11 = v01 + 1;
      m.F.row(f++) << v00, v10, v11;
      m.F.row(f++) << v00, v11, v01;
    }
  return m;
}

/// Write a float image with OpenImageIO (EXR keeps float values exactly).
inline void write_image(const std::string& path, int w, int h, int c, const std::vector<float>& px) {
  auto out = OIIO::ImageOutput::create(path);
  OIIO::ImageSpec spec(w, h, c, OIIO::TypeDesc::FLOAT);
  out->open(path, spec);
  out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  out->close();
}

}  // namespace deform_test
