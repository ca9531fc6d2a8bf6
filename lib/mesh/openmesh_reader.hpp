#pragma once
// OpenMesh as an alternative reader (MeshReadOptions::use_openmesh) and the tests' cross-check.
#include <string>

#include "mesh/polygon_soup.hpp"

namespace deform {

/// Read any format OpenMesh knows into a polygon soup, refusing the result if OpenMesh's vertex or
/// face count differs from the file's: OpenMesh silently drops faces it cannot add (non-manifold,
/// repeated index) or duplicates their vertices, which would renumber per-vertex data.
///
/// Note: OpenMesh's OBJ, OFF and PLY readers round coordinates through float.
///
/// @param path                file to read
/// @param expected_vertices   vertex count stated by the file (-1: not checked)
/// @param expected_faces      face count stated by the file (-1: not checked)
/// @return                    vertices and polygons in OpenMesh's order (the file's, when counts match)
/// @throws InputError naming the file if OpenMesh fails or the counts differ
PolygonSoup read_with_openmesh(const std::string& path, long expected_vertices, long expected_faces);

}  // namespace deform
