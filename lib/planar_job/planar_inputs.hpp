#pragma once
// Loading a planar job's inputs: its method (fields and keys read, bound to the cage), the cage
// (oriented), and the source image.
#include <Eigen/Core>
#include <memory>
#include <optional>

#include "job/job.hpp"
#include "planar_job/planar_method.hpp"
#include "planar/cage.hpp"
#include "raster/image.hpp"

namespace deform {

struct PlanarInputs {
  Cage cage;
  std::shared_ptr<PlanarMethod> method;  ///< the job's method, bound to the cage
  /// The job has no "cage" (its method needs none): `cage` is the image's rectangle and the shape a
  /// regular grid over it, `density` pixels apart (grid_mesh), unless the job gives its own mesh.
  bool whole_image = false;
  std::optional<Image> image;     ///< the source image, if the job has one
  int out_width = 0, out_height = 0;
  /// Shape points the triangulation of the cage will have (area / (0.433 density^2) + boundary +
  /// cage vertices); 0 for a job with its own mesh. Decides, with --max-memory, whether K is held
  /// whole or evaluated a block of points at a time.
  double point_estimate = 0;
};

/// Cage vertices of an OBJ polyline: its `v` lines in order (an `l` line, if present, gives the order).
Eigen::VectorXcd read_cage_obj(const std::string& path);

/// Read the method's fields, read and check the cage, bind the method to it (its own checks), refuse a
/// triangulation beyond 2e7 points, read the image. Without a cage (a method that needs none) the
/// image's rectangle is the domain. @throws JobError / InputError (/cage missing for a method that
/// needs one, /image missing without a cage)
PlanarInputs load_planar_inputs(const Job& job);

}  // namespace deform
