#pragma once
// One frame of a planar job: the method's coefficients of the frame, one product with the
// precomputed coordinates (w = K c), the quality figures, the mesh and the warped image written.
#include <memory>
#include <nlohmann/json.hpp>

#include "job/job.hpp"
#include "planar_job/planar_coordinates_stage.hpp"
#include "planar_job/planar_inputs.hpp"
#include "raster/mip_sampler.hpp"
#include "stage_cache/frame_meshes.hpp"

namespace deform {

/// What every frame of a prepared planar job reads (shared by the frames, which run in parallel).
struct PlanarFrameInputs {
  const Job* job = nullptr;
  std::shared_ptr<const PlanarInputs> in;            ///< the method, loaded from the precompute
  std::shared_ptr<const PlanarCoordinates> coords;   ///< points, faces, K
  Eigen::MatrixXd uv;                                ///< m by 2 source positions of the points
  Eigen::MatrixXi boundary;                          ///< the triangulation's boundary edges (boundary_edges)
  std::shared_ptr<const MipPyramid> pyramid;         ///< the source image's, if an image is written
  std::shared_ptr<FrameMeshes> meshes;               ///< each frame's mesh kept here if non-null (output.gltf)
};

/// The shape points mapped by coefficients c: one product w = K c with the precomputed coordinates,
/// or blocked, the same product a block of rows at a time (map_points' rows do not depend on the
/// blocking); a method whose map is no such product (MLS rigid) maps the points itself.
/// @param st  the precompute; @param method  loaded from it; @param c  s coefficients
/// @return  m mapped points
Eigen::VectorXcd map_planar_shape(const PlanarCoordinates& st, const PlanarMethod& method, const Eigen::VectorXcd& c);

/// Solve and write one frame.
/// @return  its report entry (timings, the method's and the triangulation's quality figures)
/// @throws JobError for a key that maps the shape beyond what the warp draws, RuntimeFailure for a
///         non-finite map
nlohmann::json solve_planar_frame(const PlanarFrameInputs& fi, int frame);

}  // namespace deform
