#pragma once
// Image warp by a mapped triangulation: the planar methods map the vertices of a triangulated shape,
// and the image follows affinely inside each triangle.
#include <Eigen/Core>

#include "raster/image.hpp"
#include "raster/mip_sampler.hpp"

namespace deform {

/// Largest |x| or |y| (pixels) of a destination vertex that warp_image draws: keeps every
/// edge-function product of the fixed-point rasterizer inside int64.
constexpr double kMaxWarpCoordinate = 1 << 20;

/// Output frame and quality of warp_image.
struct WarpOptions {
  int width = 0, height = 0;  ///< output frame in pixels
  /// N: coverage is sampled on an N x N grid per pixel (alpha resolution 1/N^2); 1..16.
  int supersamples = 4;
  Filter filter = Filter::kAnisotropic;  ///< source filter (see Filter)
  int max_anisotropy = 8;                ///< probes per pixel along the footprint's major axis
};

/// Warp `src` by the piecewise-affine map taking triangle F(f,:) at src_uv to the same triangle at
/// dst_xy, rendered into a width x height frame with premultiplied alpha and a transparent background.
///
/// Coordinates of both sides are continuous pixel coordinates (pixel (x, y) is [x,x+1] x [y,y+1], y down).
/// Coverage: each pixel's N x N samples are owned by at most one triangle (integer edge functions on a
/// 1/(32 N) pixel grid with a top-left fill rule), so triangles sharing an edge neither double-count nor
/// leave cracks, and alpha = owned samples / N^2 times the source alpha. Where the map folds, triangles
/// overlap and the one with the HIGHER face index owns the sample (painter's order), deterministically.
/// Colour: each triangle owning samples of a pixel is shaded once, at the pixel centre mapped through its
/// affine map (extrapolated slightly at silhouettes), with a filter following that triangle's Jacobian.
/// Both orientations are drawn (a fold flips a triangle); zero-area triangles draw nothing. Source
/// lookups beyond the source image repeat its edge pixels.
/// The result is identical for any thread count (tiles are independent).
///
/// @param src     source image, or its pyramid (build once to warp many frames of one image)
/// @param src_uv  #V by 2 source pixel coordinates
/// @param dst_xy  #V by 2 output pixel coordinates
/// @param F       #F by 3 vertex indices
/// @param opt     frame size, supersamples, filter
/// @return        opt.width x opt.height image
/// @throws RuntimeFailure on mismatched sizes, indices out of range, non-finite or huge (> 2^20 px)
///         coordinates, or bad options
Image warp_image(const Image& src, const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy,
                 const Eigen::MatrixXi& F, const WarpOptions& opt);
Image warp_image(const MipPyramid& src, const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy,
                 const Eigen::MatrixXi& F, const WarpOptions& opt);

/// warp_image into `out`, reusing its buffer when it already has the frame's size (a frame sequence then
/// allocates, page-faults and zeroes 64 MB once instead of per 2048^2 frame). Same result bit for bit.
void warp_image_into(const MipPyramid& src, const Eigen::MatrixXd& src_uv, const Eigen::MatrixXd& dst_xy,
                     const Eigen::MatrixXi& F, const WarpOptions& opt, Image& out);

}  // namespace deform
