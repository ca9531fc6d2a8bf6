#pragma once
// The triangle mesh every module exchanges: plain matrices, as in libigl.
#include <Eigen/Core>

namespace deform {

/// A triangle mesh.
struct TriMesh {
  Eigen::MatrixXd V;  ///< #V by 3 vertex positions
  Eigen::MatrixXi F;  ///< #F by 3 vertex indices (0-based), counter-clockwise seen from outside
};

}  // namespace deform
