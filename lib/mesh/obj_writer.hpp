#pragma once
// Mesh output: OBJ for every frame of a sequence (docs/DESIGN.md section 5: same vertex order and count
// every frame, round-trip digits, fast formatting) and binary PLY for compact exchange.
#include <Eigen/Core>
#include <string>

namespace deform {

/// Format a mesh as OBJ text: `v x y z` per vertex in order, optionally `vt u v` per vertex, then
/// optionally `vn x y z` per vertex, then `f a b c` (1-based; `f a/a b/b c/c` with UV, `f a//a` with
/// normals, `f a/a/a` with both: texture coordinates and normals are per vertex, indexed as it).
/// Numbers are the shortest decimal that reads back to the same double (std::to_chars), so write ->
/// read is bit-exact; -0 is written as 0 to keep outputs identical across platforms' sign
/// conventions of zero results.
///
/// @param V   #V by 3 positions
/// @param F   #F by 3 0-based vertex indices
/// @param UV  optional #V by 2 per-vertex texture coordinates (nullptr: none)
/// @param N   optional #V by 3 per-vertex normals (nullptr: none; vertex_normals.hpp makes them)
/// @return    the whole file as one string
/// @throws RuntimeFailure if the shapes are wrong, an index is out of range or V holds NaN/inf
std::string format_obj(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                       const Eigen::MatrixXd* UV = nullptr, const Eigen::MatrixXd* N = nullptr);

/// Write format_obj(V, F, UV, N) to `path` atomically (write_file_atomic: a killed task leaves no
/// half-written frame).
///
/// @param path  output file (folders are created)
/// @param V     #V by 3 positions
/// @param F     #F by 3 0-based vertex indices
/// @param UV    optional #V by 2 texture coordinates
/// @param N     optional #V by 3 normals
/// @throws RuntimeFailure as format_obj, or if the file cannot be written
void write_obj(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               const Eigen::MatrixXd* UV = nullptr, const Eigen::MatrixXd* N = nullptr);

/// Write a binary little-endian PLY atomically: `double x y z` per vertex (full precision, so
/// read_mesh gives the same bits back), `uchar int` vertex_indices per face.
///
/// @param path  output file
/// @param V     #V by 3 positions
/// @param F     #F by 3 0-based vertex indices
/// @throws RuntimeFailure as format_obj, or if the file cannot be written
void write_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace deform
