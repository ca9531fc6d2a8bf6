#pragma once
// PLY reading (ASCII and binary, either byte order) without OpenMesh: OpenMesh's PLY reader rounds
// double coordinates through float, so a mesh written by write_ply would not read back to the bit.
#include <string>

#include "mesh/polygon_soup.hpp"

namespace deform {

/// Parse a PLY file already read into memory.
///
/// Reads element `vertex` (properties x, y, z of any scalar type; others skipped) and element
/// `face` (list property `vertex_indices` or `vertex_index`); other elements are skipped.
///
/// @param path   file name for messages
/// @param bytes  whole file contents
/// @return       vertices and faces
/// @throws InputError naming the file: not a PLY header, unknown type, missing x/y/z or face list,
///         truncated body, non-numeric ASCII token, face index out of range
PolygonSoup parse_ply(const std::string& path, const std::string& bytes);

}  // namespace deform
