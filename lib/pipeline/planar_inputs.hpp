#pragma once
// Loading a planar job's inputs: the cage (oriented), the shape to map (a triangulation of the cage
// interior or the user's 2D mesh), the source image, and the per-frame targets of the keys.
#include <Eigen/Core>
#include <optional>

#include "job/job.hpp"
#include "planar/cage.hpp"
#include "raster/image.hpp"

namespace deform {

struct PlanarInputs {
  Cage cage;
  Eigen::VectorXcd controls;      ///< p2p / mls control points (pixels)
  std::optional<Image> image;     ///< the source image, if the job has one
  int out_width = 0, out_height = 0;
};

/// Cage vertices of an OBJ polyline: its `v` lines in order (an `l` line, if present, gives the order).
Eigen::VectorXcd read_cage_obj(const std::string& path);

/// Read and check the cage, control points and image. @throws JobError / InputError
PlanarInputs load_planar_inputs(const Job& job);

/// The keys' targets at `frame`, linear between keys and held outside them: a target cage (in the
/// cage's oriented order) or control-point targets.
Eigen::VectorXcd planar_targets(const Job& job, const Cage& cage, int frame);

}  // namespace deform
