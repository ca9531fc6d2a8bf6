#pragma once
// Figures that tell a good skinning from a collapsing one (report.json, benchmarks).
#include <Eigen/Core>

namespace deform {

/// Signed volume enclosed by a closed, outward-oriented triangle mesh (divergence theorem); for an
/// open mesh it is the volume of the cone from the origin, still comparable between poses.
///
/// @param V  #V by 3 positions
/// @param F  #F by 3 faces
double signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

/// Smallest ratio deformed/rest of any edge length (each face's 3 edges): 1 for a rigid motion,
/// near 0 when a joint collapses.
///
/// @param rest      #V by 3 rest positions
/// @param deformed  #V by 3 deformed positions
/// @param F         #F by 3 faces
double min_edge_length_ratio(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed, const Eigen::MatrixXi& F);

}  // namespace deform
