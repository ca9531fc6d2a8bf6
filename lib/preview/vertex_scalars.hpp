#pragma once
// Per-vertex scalars a preview can be coloured by that need only the meshes themselves
// (`deform preview --colour-by`); fields that need a job's data (influence fields) come from the job's kind.
#include <Eigen/Core>

namespace deform {

/// |V_i - W_i| per vertex: the distance of each vertex to its namesake in another run's frame.
/// @param V, W  #V by 3 each (same vertex count; the caller checks and names the file)
Eigen::VectorXd vertex_distance(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W);

/// Per vertex, the mean over its incident edges of |deformed edge| / |rest edge| (1 = no stretch):
/// the per-vertex form of the edge-length ratio of skinning/deformation_quality.hpp. A vertex of no
/// edge, or whose rest edges all have length 0, gets NaN (drawn grey).
/// @param rest, deformed  #V by 3 each
/// @param F               #F by 3, the topology of both
Eigen::VectorXd vertex_edge_length_ratio(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed, const Eigen::MatrixXi& F);

}  // namespace deform
