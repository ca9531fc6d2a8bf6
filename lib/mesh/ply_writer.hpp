#pragma once
// PLY output of a mesh with per-vertex colours and per-vertex scalar fields (the pictures of
// `deform diff --image` and `deform export weights -o W.ply`): binary little-endian, the layout
// parse_ply reads back (it skips the extra properties) and MeshLab, Blender and OpenMesh show as
// vertex colours.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace deform {

/// One per-vertex scalar property of a coloured PLY (written as `property float NAME`).
struct PlyScalar {
  std::string name;        ///< property name: letters, digits, '_' (not x, y, z, red, green, blue)
  Eigen::VectorXd values;  ///< #V values (NaN allowed: a vertex without a value)
};

/// Write a binary little-endian PLY atomically: per vertex `double x y z` (full precision, as
/// write_ply), `uchar red green blue`, then one `float` per scalar in the order given; per face
/// `uchar int vertex_indices`. Comment lines (one per entry of `comments`) follow the format line.
/// The bytes depend on the arguments only (no date, no host).
///
/// @param path      output file
/// @param V         #V by 3 positions, finite
/// @param F         #F by 3 0-based vertex indices
/// @param colours   #V by 3 colours, 0..255 per channel
/// @param scalars   per-vertex fields, each #V values
/// @param comments  header comments (no newline inside)
/// @throws RuntimeFailure for shapes that disagree, a bad property name or comment, a non-finite
///         vertex, or a failed write
void write_coloured_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                        const Eigen::Matrix<unsigned char, Eigen::Dynamic, 3>& colours,
                        const std::vector<PlyScalar>& scalars = {},
                        const std::vector<std::string>& comments = {});

}  // namespace deform
