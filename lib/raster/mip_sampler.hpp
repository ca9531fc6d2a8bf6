#pragma once
// Filtered lookups in an image: a box-filtered mip pyramid, sampled bilinearly, trilinearly, or
// anisotropically along the major axis of a pixel's source footprint (the way GPUs filter textures).
#include <vector>

#include "raster/image.hpp"

namespace deform {

/// Levels of a mip pyramid: level 0 is the image, level l+1 the 2x2 box average of level l, of size
/// ceil(w/2) x ceil(h/2) (an odd last row/column is averaged with its clamped copy), down to 1 x 1.
/// Level-l continuous coordinates are level-0 coordinates divided by 2^l.
struct MipPyramid {
  std::vector<Image> levels;
};

/// Build the pyramid of `img` (premultiplied RGBA, so averaging is correct at silhouettes).
MipPyramid build_mip_pyramid(const Image& img);

/// How a source footprint is filtered.
enum class Filter {
  kBilinear,    ///< level 0 only, bilinear: right at magnification, aliases when shrinking
  kTrilinear,   ///< isotropic: level from the footprint's major axis (blurs anisotropic shrinking)
  kAnisotropic  ///< level from major axis / probes, up to max_anisotropy trilinear probes along it
};

/// Per-triangle filter set-up derived from the affine map's Jacobian (constant on a triangle).
struct Footprint {
  float step_x = 0, step_y = 0;  ///< offset between probes, level-0 source pixels
  int probes = 1;                ///< trilinear lookups along the major axis
  int level = 0;                 ///< finer mip level
  float blend = 0;               ///< weight of level + 1 (0: bilinear on `level` only)
};

/// Filter set-up for the footprint J * (unit output pixel), J = d source / d output (2 x 2, row-major
/// {dxs/dx, dxs/dy, dys/dx, dys/dy}), in a pyramid of `levels` levels.
///
/// Singular values s1 >= s2 of J give the ellipse axes; n = min(max_anisotropy, ceil(s1 / s2)) probes
/// are spaced along the major axis and each filters at level log2(s1 / n), clamped to [0, levels-1].
Footprint make_footprint(const double J[4], int levels, Filter filter, int max_anisotropy);

/// Bilinear lookup at continuous coordinates (x, y) of one level (pixel centres at +0.5), clamped to the
/// edge. At a pixel centre it returns that pixel exactly.
void sample_bilinear(const Image& level, double x, double y, float out[4]);

/// Filtered lookup at level-0 coordinates (x, y) with a footprint from make_footprint.
void sample_footprint(const MipPyramid& mip, const Footprint& fp, double x, double y, float out[4]);

}  // namespace deform
