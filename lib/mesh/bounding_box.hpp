#pragma once
// The bounding-box diagonal: the length scale of a mesh, which relative tolerances multiply (the
// zero-area test of check_mesh, the diff's relative error, the anchor fit's distance report).
#include <Eigen/Core>

namespace deform {

/// Length of the diagonal of the axis-aligned bounding box of the finite rows of V. A row with a
/// NaN or infinite coordinate is skipped, so that one bad vertex does not make every relative
/// tolerance NaN (check_mesh reports it on its own). For finite V the value is exactly
/// (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm().
///
/// @param V  #V by 3 positions (#V may be 0)
/// @return   |max - min| over the finite rows; 0 if there is none
/// @throws InternalError if V has rows but not 3 columns
double bounding_box_diagonal(const Eigen::MatrixXd& V);

}  // namespace deform
