#pragma once
// The preview camera: orthographic, looking at a mesh's bounding box from a direction given by an
// azimuth and an elevation, scaled so that the box fills the picture but for a margin.
//
// Orthographic on purpose: screen-space barycentric coordinates are then the surface's own (no
// perspective division), so colours, texture coordinates and edge distances interpolate linearly in
// the rasterizer, and the framing of a box is exact (its projected corners bound its projection).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <string>

namespace deform {

/// How the camera looks at the box it frames (`deform preview --camera AZ,EL[,ZOOM[,X,Y,Z]]`).
struct CameraView {
  double azimuth = 0;     ///< degrees about +y; 0 looks along -z (the viewer on the +z side), 90 along -x
  double elevation = 0;   ///< degrees above the xz plane; 90 looks straight down -y
  double zoom = 1;        ///< > 0: scale about the box's centre (2 = twice as large)
  double margin = 0.05;   ///< fraction of the picture's smaller side left empty on each side, in [0, 0.45]
  bool y_down = false;    ///< a planar job's pixel coordinates: +y points down the picture
  /// The world point at the picture's centre; NaN (default) = the box's centre.
  Eigen::Vector3d target{std::numeric_limits<double>::quiet_NaN(), 0, 0};
};

/// A placed orthographic camera. A world point p maps to the pixel plane (raster/image.hpp convention)
///   x = width / 2 + scale * (p - centre) . right,   y = height / 2 - scale * (p - centre) . up,
/// and to the depth (p - centre) . forward: smaller is nearer the viewer.
struct Camera {
  int width = 0, height = 0;            ///< picture size, pixels
  Eigen::Vector3d right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};  ///< orthonormal, right-handed
  Eigen::Vector3d centre{0, 0, 0};      ///< world point at the picture's centre
  double scale = 1;                     ///< pixels per world unit, > 0

  /// The pixel-plane position (x, y) and depth of `p`.
  Eigen::Vector3d project(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - centre;
    return {0.5 * width + scale * d.dot(right), 0.5 * height - scale * d.dot(up), d.dot(forward)};
  }
};

/// The camera that frames the box [lo, hi] seen from `view`: the projections of the box's 8 corners
/// span (1 - 2 margin) of the picture along its tighter axis, centred (zoom 1, target unset). Every
/// frame of a sequence is drawn with the camera of the REST mesh's box, so frames line up.
///
/// @param lo, hi         box corners, lo <= hi (a flat or point box is allowed: its extent is taken as
///                       at least 1e-12 of its size, or 1 for a point)
/// @param width, height  picture size, >= 1
/// @param view           direction, zoom, margin, target
/// @throws InternalError for a non-finite box or a view outside its documented ranges (callers check
///         user input first: parse_camera_view)
Camera frame_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int width, int height, const CameraView& view);

/// The view of a picture drawn without a camera of the user's (export weights, diff --image): it
/// looks along the box's thinnest axis, so that the widest side of the mesh faces the viewer: along
/// -z (the preview's default) unless x or y is strictly thinner than z; then along -x (azimuth 90)
/// when x is not thicker than y, else straight down (elevation 90).
///
/// @param lo, hi  box corners, lo <= hi
CameraView broadside_view(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

/// `AZ,EL`, `AZ,EL,ZOOM` or `AZ,EL,ZOOM,X,Y,Z` (degrees, degrees, factor, the target point in world
/// units). @return false (with `why`) for anything else, a non-finite number, or a zoom <= 0.
bool parse_camera_view(const std::string& text, CameraView& view, std::string& why);

}  // namespace deform
