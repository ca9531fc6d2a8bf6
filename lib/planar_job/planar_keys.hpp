#pragma once
// The two key types of the position-driven planar methods: a target cage per key (cauchy-green,
// szego, and every method that interpolates the cage, harmonic included) and control-point targets
// per key (p2p, mls). Both interpolate positions the job's way (PlanarKeyTimes, interpolate_keyed).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "planar_job/planar_method.hpp"
#include "planar/cage.hpp"

namespace deform {

/// Keys `{"frame": F, "cage": [[x, y], ...]}`: a target cage, same count and order as the source cage.
struct CageKeys {
  PlanarKeyTimes times;
  std::vector<Eigen::VectorXcd> given;   ///< per key, in the job's (input) order
  std::vector<Eigen::VectorXcd> target;  ///< per key, in the cage's counter-clockwise order (after bind)
  std::vector<std::string> paths;        ///< per key, "/keys/i"
};

/// Read every key's "cage". @throws JobError at /keys/i/cage (count differs from an inline cage)
CageKeys read_cage_keys(PlanarMethodFields& fields);

/// Orient the targets like the cage (orient_like). @throws JobError at /keys/i/cage for a vertex
/// count other than the cage's (a cage read from an OBJ is counted only here)
void bind_cage_keys(CageKeys& keys, const Cage& cage, const std::string& job_file);

/// Control points `"controls": [[x, y], ...]` and keys `{"frame": F, "controls": [...]}` of targets.
struct ControlKeys {
  Eigen::VectorXcd controls;             ///< p control points
  PlanarKeyTimes times;
  std::vector<Eigen::VectorXcd> target;  ///< per key, p targets
};

/// Read "controls" (required, at least one point) and every key's "controls" (p targets each).
/// @throws JobError at the field
ControlKeys read_control_keys(PlanarMethodFields& fields);

/// @throws JobError at /controls/i for a control point outside the cage
void check_controls_inside(const ControlKeys& keys, const Cage& cage, const std::string& job_file);

}  // namespace deform
