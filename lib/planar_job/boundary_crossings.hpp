#pragma once
// Global injectivity of a written planar frame. The maps of chapters 3 and 4 keep f' away from zero,
// which makes them locally one-to-one only: a handle turned by 1080 degrees folds no triangle, yet the
// image of the boundary winds over itself and the warped image overlaps itself. A map of a disk-like
// domain is one-to-one exactly when its boundary image is a simple curve, so the count of the mapped
// boundary's self-crossings is the figure that says so.
#include <Eigen/Core>

namespace deform {

/// The boundary edges of a triangulation: the edges used by exactly one triangle, as (smaller,
/// larger) vertex pairs in increasing order. Computed once per job (the triangulation is fixed).
///
/// @param F  #F by 3 triangles
/// @return   #E by 2 vertex pairs
Eigen::MatrixXi boundary_edges(const Eigen::MatrixXi& F);

/// Proper crossings between mapped boundary edges: pairs of edges without a common vertex whose
/// interiors cross; touching or collinear overlaps are not counted.
///
/// @param xy     #V by 2 mapped vertex positions
/// @param edges  #E by 2 boundary edges (boundary_edges)
/// @return       the number of crossing pairs; 0 for a simple boundary image
long boundary_crossings(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& edges);

/// Whether the mapped triangulation covers some point twice (the report's `quality.overlaps`): true
/// when the mapped boundary crosses itself, or when both orientations occur among the mapped
/// triangles (a fold: a triangle turned over lies on the same side of an edge it shares with an
/// unturned one, so the two overlap). A triangle whose mapped area is within 1e-12 of the largest
/// one's counts for neither orientation. Why this is the whole answer: with every triangle of one
/// orientation the number of triangles covering a point w is the winding number of the mapped
/// boundary around w (the argument principle on a piecewise-linear map); with the boundary's images
/// simple and pairwise disjoint, that number is 0 or 1 everywhere for a connected triangulation, so
/// no point is covered twice. A mirror image (every triangle turned over) does not overlap.
/// Touching without a proper crossing (a vertex landing on an edge) is not detected.
///
/// @param xy         #V by 2 mapped vertex positions
/// @param F          #F by 3 triangles
/// @param crossings  boundary_crossings(xy, boundary_edges(F))
/// @return           true when the image overlaps itself
bool image_overlaps(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F, long crossings);

}  // namespace deform
