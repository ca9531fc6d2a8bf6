#pragma once
// A welded mesh with per-corner texture coordinates as a glTF render mesh. deform welds a rig's
// corners by position (its solves need one vertex per surface point, or the stitching would crack at
// UV seams), while glTF stores one texture coordinate per vertex: a seam vertex becomes one glTF
// vertex per distinct coordinate, each following its welded vertex in every frame.
#include <Eigen/Core>
#include <vector>

namespace deform {

struct CornerSplit {
  std::vector<int> source;  ///< #R: the welded vertex each render vertex follows
  Eigen::MatrixXi F;        ///< #F by 3 render vertex indices, the faces in the input's order
  Eigen::MatrixXd uv;       ///< #R by 2 texture coordinates
};

/// Render vertices = the distinct (welded vertex, corner coordinate) pairs, numbered in the order of
/// their first corner (face by face, corner by corner): deterministic, and without a seam the identity
/// numbering of the vertices in first-use order.
///
/// @param F          #F by 3 welded vertex indices
/// @param corner_uv  3#F by 2 texture coordinates, row 3f + c for corner c of face f
/// @return           the split; source.size() >= the vertices the faces use
/// @throws InternalError if corner_uv is not 3#F by 2
CornerSplit split_corners_by_uv(const Eigen::MatrixXi& F, const Eigen::MatrixXd& corner_uv);

/// Positions of the render vertices: row r = V.row(split.source[r]).
///
/// @param V  #V by 3 welded positions
Eigen::MatrixXd gather_rows(const Eigen::MatrixXd& V, const std::vector<int>& source);

}  // namespace deform
