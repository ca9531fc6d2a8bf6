#pragma once
// A planar job's frame beside its source (`deform preview --side-by-side`): the source image with
// the rest cage drawn over it on the left; on the right the warped image (the frame's triangulation
// textured with the source through its texture coordinates), its triangles drawn as a wireframe and
// its boundary, the image of the cage's boundary under the frame's map, drawn as the cage is.
//
// The right panel shows the cage's image under the map, not a method's target cage: for coordinates
// that do not interpolate (Cauchy-Green, thesis section 3.2) the two differ, and the map's image is
// what the warped picture shows.
#include <Eigen/Core>

#include "mesh/tri_mesh.hpp"
#include "preview/camera.hpp"
#include "preview/render_mesh.hpp"
#include "raster/image.hpp"

namespace deform {

/// Draw the segments between consecutive rows of `points` (closed: also last -> first) into `image`,
/// 2 pixels wide, in the given colour, through `camera` (serial, so deterministic).
/// @param points  n by 3 world points
void draw_polyline(Rgba8Image& image, const Camera& camera, const Eigen::MatrixXd& points, bool closed, const Rgb8& colour);

/// The picture described above: 2 * camera.width by camera.height (the left panel, then the right).
///
/// @param source  the job's source image (premultiplied, raster/image.hpp)
/// @param cage    n by 3 rest cage vertices (z = 0), picture coordinates
/// @param frame   the frame's mapped triangulation (z = 0)
/// @param uv      #V by 2 texture coordinates of `frame` into `source` (v up), or nullptr (untextured)
/// @param camera  one panel's camera (y_down; frame_box of the rest scene): both panels use it
/// @param options the frame's options: shading off (unlit), its edge colour for the wireframe
Rgba8Image planar_side_by_side(const Image& source, const Eigen::MatrixXd& cage, const TriMesh& frame,
                               const Eigen::MatrixXd* uv, const Camera& camera, const PreviewOptions& options);

}  // namespace deform
