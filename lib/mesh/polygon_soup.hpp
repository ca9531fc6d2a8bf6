#pragma once
// Vertices and polygons exactly as a file stores them, before fan triangulation and checks: what
// the format readers (PLY, OpenMesh) hand to read_mesh.
#include <vector>

namespace deform {

/// Polygons as stored in a file.
struct PolygonSoup {
  std::vector<double> xyz;      ///< 3 #V: x y z of each vertex, in file order
  std::vector<int> face_sizes;  ///< #F: corner count of each face
  std::vector<int> corners;     ///< sum of face_sizes: 0-based vertex indices, face after face
};

}  // namespace deform
