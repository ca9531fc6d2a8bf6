#pragma once
// Per-vertex normals for the outputs that carry them (OBJ `vn`, glTF NORMAL): one function, so an
// OBJ frame and the same frame in a .glb have the same normals.
#include <Eigen/Core>

namespace deform {

/// Area-weighted vertex normals: each vertex's normal is the normalised sum of the unnormalised
/// normals (b - a) x (c - a) of its faces, i.e. of its faces' normals weighted by twice their area
/// (the usual shading normal; it does not depend on how a face's corners are listed, only on the
/// winding). Summed in face order, so the result is deterministic for any thread count. A vertex
/// whose faces have no area (or that no face uses) gets (0, 0, 1): a unit vector, as glTF requires
/// of NORMAL, rather than NaN.
///
/// @param V  #V by 3 positions
/// @param F  #F by 3 0-based vertex indices (in range; checked by the callers' writers)
/// @return   #V by 3 unit normals
Eigen::MatrixXd vertex_normals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

}  // namespace deform
