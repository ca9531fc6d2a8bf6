#pragma once
// The planar precompute stage ("planar-coordinates"): the shape's points (the cage interior's
// triangulation, or the job's own 2D mesh) and the coordinate matrix K of the job's method at them,
// cached. A K beyond half of --max-memory is never held: the entry then keeps the points only and
// every frame evaluates K a block of points at a time, with the same bytes as a whole K.
#include <Eigen/Core>
#include <complex>
#include <memory>

#include "core/blob.hpp"
#include "job/job.hpp"
#include "planar_job/planar_inputs.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// The stage's result, K a view into the cache entry (a mapped file on a hit: a farm task pays no
/// copy of it).
struct PlanarCoordinates {
  using CMap = Eigen::Map<const Eigen::MatrixXcd>;
  using FMap = Eigen::Map<const Eigen::MatrixXcf>;
  Blob blob;                 ///< owns what the views point into
  Eigen::VectorXcd z;        ///< m shape points
  Eigen::MatrixXi F;         ///< triangles over the points
  CMap K{nullptr, 0, 0};     ///< m by s (precision "double", held whole)
  FMap Kf{nullptr, 0, 0};    ///< m by s (precision "float", held whole)
  Eigen::Index columns = 0;  ///< s
  bool single = false;       ///< precision "float"
  bool blocked = false;      ///< K evaluated per frame in blocks of `block` points
  Eigen::Index block = 0;    ///< points per block; 0 when K is held whole
  double k_bytes = 0;        ///< what a whole K takes (the figure that decided `blocked`)
};

/// Run (or load from the cache) the stage. The cache key holds the oriented cage, the shape source,
/// the precision and the method's own parameters (PlanarMethod::hash).
/// @param in  the job's inputs, the method bound to the cage (and loaded from the entry afterwards)
/// @throws InputError for a job mesh off the plane or outside the cage
std::shared_ptr<PlanarCoordinates> planar_coordinates(const Job& job, const PlanarInputs& in, StageCache& cache);

}  // namespace deform
