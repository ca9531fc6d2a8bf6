#pragma once
// A picture of a triangle mesh: `deform preview`'s frames, and the coloured mesh pictures of other
// commands. Headless and deterministic: the software rasterizer of rasterize.hpp (no GPU, no
// display), the same bytes for any thread count. docs/DESIGN.md section 5.8.
//
// Shading is Lambert's with one fixed light in camera space (preview_light): a face or pixel of base
// colour c gets  c * (kPreviewAmbient + kPreviewDiffuse * max(0, n . L)),  n the unit normal turned
// towards the viewer (both sides of a surface are lit alike). Flat: n is the face's normal; Gouraud:
// the barycentric blend of the vertex normals (mesh/vertex_normals.hpp), normalised per pixel. Colours
// are rounded half up to bytes.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>

#include "core/colour_map.hpp"
#include "mesh/tri_mesh.hpp"
#include "preview/camera.hpp"
#include "raster/image.hpp"
#include "raster/png_file.hpp"

namespace deform {

enum class Shading { kFlat, kGouraud };

/// The light's direction in camera coordinates (right, up, back): from the upper left, behind the viewer.
inline Eigen::Vector3d preview_light(const Camera& c) {
  return (-0.4 * c.right + 0.5 * c.up - 1.0 * c.forward).normalized();
}
constexpr double kPreviewAmbient = 0.25;  ///< light that reaches every face
constexpr double kPreviewDiffuse = 0.75;  ///< Lambert term's weight

struct PreviewOptions {
  Shading shading = Shading::kGouraud;
  bool lit = true;                          ///< false: base, scalar or texture colours as they are (planar pictures)
  Rgb8 surface{{200, 200, 200}};            ///< base colour of a face without scalar or texture
  Rgb8 background{{255, 255, 255}};         ///< opaque background
  bool edges = false;                       ///< draw the visible triangle edges
  Rgb8 edge_colour{{30, 30, 30}};
  double edge_width = 1.0;                  ///< pixels: a pixel within edge_width / 2 of its face's edge is edge
  // Per-vertex scalar colouring (render_mesh's vertex_scalar): value -> [0, 1] by [scalar_min,
  // scalar_max] (NaN = the field's own finite min / max), then `palette` (core/colour_map.hpp).
  Palette palette = Palette::kViridis;
  double scalar_min = std::numeric_limits<double>::quiet_NaN();
  double scalar_max = std::numeric_limits<double>::quiet_NaN();
  bool colour_bar = true;                   ///< with a scalar: a bar with min / max labels at the left
  // Texture: the mesh's texture coordinates into `texture` (u right, v up: v = 1 is the image's top row).
  const Eigen::MatrixXd* uv = nullptr;      ///< #V by 2, or nullptr
  const Image* texture = nullptr;           ///< premultiplied RGBA (raster/image.hpp), bilinear, clamped at the border
  // Per-vertex colours (pictures of several fields at once, thesis Fig. 2.1's influence fields):
  // interpolated per pixel and lit like the surface. Used when no vertex_scalar is given; before a texture.
  const Eigen::MatrixXf* vertex_colours = nullptr;  ///< #V by 3 in [0, 1], or nullptr
};

/// What a picture shows, for the caller's checks (a camera that sees nothing) and labels.
struct PreviewStats {
  long covered_pixels = 0;  ///< pixels covered by a face
  double scalar_min = std::numeric_limits<double>::quiet_NaN();  ///< the range the palette used
  double scalar_max = std::numeric_limits<double>::quiet_NaN();
};

/// Render `mesh` seen by `camera`.
///
/// @param mesh           V #V by 3, F #F by 3 (faces with a non-finite or out-of-range vertex: see
///                       rasterize_bands; an index out of range is an InternalError)
/// @param camera         placement and picture size (frame_box)
/// @param options        shading, colours, edges, scalar range, texture
/// @param vertex_scalar  #V values coloured through the palette (NaN values grey), or nullptr;
///                       interpolated per pixel, then mapped (so a band of the palette stays sharp)
/// @param stats          if not null, receives coverage and the scalar range used
/// @return               camera.width x camera.height opaque RGBA8 picture
/// @throws InternalError for inconsistent sizes (uv, scalar rows != #V); RuntimeFailure if the colour
///         bar's labels cannot be drawn (no font; only when a scalar and colour_bar are given)
Rgba8Image render_mesh(const TriMesh& mesh, const Camera& camera, const PreviewOptions& options,
                       const Eigen::VectorXd* vertex_scalar = nullptr, PreviewStats* stats = nullptr);

/// The colour bar render_mesh draws: a vertical bar of the palette at the picture's left, `hi` at the
/// top, with the two values printed above and below it. Drawn only when the picture is >= 64 x 64.
void draw_colour_bar(Rgba8Image& image, Palette palette, double lo, double hi);

}  // namespace deform
