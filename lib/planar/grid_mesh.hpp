#pragma once
// A regular triangulated grid over an image, the shape a planar job without a cage maps: every
// vertex moves by the method's map and the image follows affinely inside each triangle (a forward
// dense-grid warp, raster/warp_image).
#include "planar/triangulate_cage.hpp"

namespace deform {

/// Grid over [0, width] x [0, height]: columns x_i = min(i * spacing, width), i = 0..ceil(width /
/// spacing) (the last one on the edge however the spacing divides it), rows alike; two triangles per
/// cell, counter-clockwise in (x, y). Vertex (i, j) is index j * (columns) + i.
///
/// @param width, height  the rectangle in pixels, > 0
/// @param spacing        grid step in pixels, > 0
/// @return               the mesh, (ceil(w/s) + 1) (ceil(h/s) + 1) vertices, 2 ceil(w/s) ceil(h/s) triangles
/// @throws InternalError for a non-positive size or spacing, or more than 2e7 vertices (the job's
///         /density is checked against that limit before)
PlanarMesh grid_mesh(double width, double height, double spacing);

/// The vertex count of grid_mesh(width, height, spacing), as a double (no overflow for any spacing).
double grid_mesh_points(double width, double height, double spacing);

}  // namespace deform
