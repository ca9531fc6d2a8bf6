#pragma once
// Explicit winding of a conformal target-cage key (thesis 4.3.3, 4.7.2). A cage holds directions, not
// turns: without more, a key is unwrapped against the previous one the short way, so one key step
// turns an edge by less than pi. A key's `"edge_angles": [degrees, ...]` (one per edge, in the job's
// edge order: edge e runs vertex e -> e+1) gives each edge's accumulated rotation from the source
// cage, so one key step may turn a part by any number of full turns. The angles must agree with the
// key's cage (each congruent, modulo 360, to the rotation of that edge's direction) and wind alike
// (the same number of full turns on every edge: a corner cannot open by a full turn and stay a map).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planar/cage.hpp"
#include "planar_job/planar_method.hpp"

namespace deform {

/// How far (degrees) an edge angle may be from its cage's edge rotation, modulo 360: target cages
/// are written with rounded coordinates.
constexpr double kEdgeAngleToleranceDegrees = 0.5;

/// A key's "edge_angles" (degrees, finite), or empty when it has none.
/// @throws JobError at /keys/k/edge_angles for an empty list, at /keys/k/edge_angles/e for a
///         non-number or an angle beyond +-3.6e6 degrees
std::vector<double> read_edge_angles(JsonObject& key);

/// The full turns k that the edge angles add to the key's cage: every edge e's angle is
/// target_edge_rotations(cage, target)[e] + 2 pi k (within kEdgeAngleToleranceDegrees).
///
/// @param cage     n vertices, counter-clockwise (cage.was_clockwise maps the job's edge order)
/// @param target   n target vertices in cage order, checked by theta_from_target_cage
/// @param degrees  n edge angles in the job's edge order
/// @param file     job file, for the messages
/// @param path     the key's "/keys/k/edge_angles"
/// @return         k
/// @throws JobError at path (wrong count) or at path/e: an angle that disagrees with the cage's edge,
///         or one that winds a different number of turns than edge 0
long edge_angle_turns(const Cage& cage, const Eigen::VectorXcd& target, const std::vector<double>& degrees,
                      const std::string& file, const std::string& path);

}  // namespace deform
