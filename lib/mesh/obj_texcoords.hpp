#pragma once
// The texture coordinates of an OBJ file (read_mesh reads positions and faces only).
#include <Eigen/Core>
#include <string>

namespace deform {

/// The `vt u v` records of an OBJ file, in file order (a third coordinate is ignored).
///
/// @param path  OBJ file
/// @return      #VT by 2 texture coordinates (0 rows if the file has none)
/// @throws InputError naming the file and line for an unreadable file or a `vt` without two numbers
Eigen::MatrixXd read_obj_texcoords(const std::string& path);

}  // namespace deform
