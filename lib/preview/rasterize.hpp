#pragma once
// The z-buffered triangle rasterizer under every preview (render_mesh.hpp): pixel centres, a
// top-left rule on shared edges, the nearer depth wins and an exact tie keeps the lower face index.
// Work is split into bands of rows, each band rasterized by one thread with the faces in index
// order, so the result is the same for any thread count (core/parallel.hpp).
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace deform {

/// Rows per band of the rasterizer: small enough that a band's buffers stay in cache.
constexpr int kRasterBandRows = 16;

/// What covers each pixel of one band of rows.
struct RasterBand {
  int y0 = 0, rows = 0, width = 0;  ///< the band holds picture rows [y0, y0 + rows)
  std::vector<int> face;            ///< rows * width: the visible face, -1 none
  std::vector<float> depth;         ///< its depth at the pixel centre (camera.hpp: smaller is nearer)
  std::vector<float> bary;          ///< 3 per pixel: the barycentric weights of the face's vertices 0, 1, 2
};

/// Rasterize the faces F of the projected vertices P and hand every band to `shade` (on the thread
/// that rasterized it; bands in any order, each once).
///
/// A pixel (x, y) is covered by a face when its centre (x + 0.5, y + 0.5) is inside the projected
/// triangle, or on an edge the top-left rule gives to it (of two faces sharing an edge exactly one
/// covers a centre on it). Faces of zero projected area and faces with a non-finite vertex cover
/// nothing. Both orientations are drawn (no back-face culling).
///
/// @param P              #V by 3: pixel-plane x, y and depth per vertex (Camera::project)
/// @param F              #F by 3 vertex indices into P
/// @param width, height  picture size, >= 1
/// @param shade          shade(band): called once per band of kRasterBandRows rows (the last may be shorter)
void rasterize_bands(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F, int width, int height,
                     const std::function<void(const RasterBand& band)>& shade);

/// The whole picture's coverage (for tests and tools): face index per pixel, -1 none; row-major.
std::vector<int> rasterize_face_ids(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F, int width, int height);

}  // namespace deform
