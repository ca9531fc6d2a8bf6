#pragma once
// Writing a frame's mesh in the format its file name asks for (read_mesh's counterpart).
#include <Eigen/Core>
#include <string>

namespace deform {

/// Write a mesh by extension: `.obj` (with texture coordinates when given) or `.ply` (binary; PLY
/// output carries positions and faces only). Atomic, round-trip precision (see obj_writer.hpp).
/// With `normals`, an OBJ also gets `vn` lines: vertex_normals(V, F), referenced by the faces.
///
/// @param path  target file, ending in .obj or .ply (case-insensitive)
/// @param V     #V by 3 positions
/// @param F     #F by 3 0-based vertex indices
/// @param UV       optional #V by 2 texture coordinates (OBJ only)
/// @param normals  OBJ only: write per-vertex normals (`output.normals` of a job)
/// @throws RuntimeFailure for another extension or a failed write
void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                const Eigen::MatrixXd* UV = nullptr, bool normals = false);

}  // namespace deform
