#pragma once
// A triangulation of the cage interior, the shape whose vertices the planar methods map (thesis 3.4:
// "the image was represented as a texture map on a triangulation of the 2D domain").
#include <Eigen/Core>

#include "planar/cage.hpp"

namespace deform {

/// A planar triangle mesh.
struct PlanarMesh {
  Eigen::VectorXcd z;  ///< #V vertices; the first n are the cage vertices, in cage order
  Eigen::MatrixXi F;   ///< #F by 3 vertex indices, counter-clockwise
};

/// Boundary-conforming quality triangulation of the cage interior (concave cages included).
///
/// The boundary is the cage itself: its vertices plus its edges subdivided uniformly into pieces no
/// longer than max_edge_length. The interior is a constrained Delaunay refinement (CGAL's
/// Delaunay_mesher_2, Ruppert/Shewchuk style) with every edge at most max_edge_length and triangle
/// angles at least about 20.7 degrees (shape bound 0.125), except where a cage corner is itself sharper.
/// The refinement may split boundary pieces further; those points lie on the cage edges.
///
/// @param cage             n vertices, counter-clockwise
/// @param max_edge_length  target edge length in cage units (pixels), > 0
/// @return                 the mesh; deterministic for the same input
/// @throws InternalError if max_edge_length is not positive or would create more than 20 million
///         boundary points (the job's /density is checked against both before)
PlanarMesh triangulate_cage(const Cage& cage, double max_edge_length);

}  // namespace deform
