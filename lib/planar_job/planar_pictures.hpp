#pragma once
// Pictures of a planar job's functions (docs/DESIGN.md section 5, "Coordinate and derivative
// pictures"): the coordinate functions k_j as images of re, im and |k_j| over the source domain
// Omega and over the deformed domain g(Omega) of a frame (thesis Figs. 3.5-3.13), and the
// derivative g' of a frame's holomorphic map as |g'| and arg g'. Each picture is one float EXR
// (write_value_exr: channels Y and mask).
#include <complex>
#include <string>

#include "job/job.hpp"
#include "stage_cache/prepared_job.hpp"
#include "stage_cache/stage_cache.hpp"

namespace deform {

/// The raster grid over a box: point (x, y) = origin + step * (x, y), x < width, y < height (the
/// centre of pixel (x, y)); the longer side of the box has `resolution` pixels.
struct PictureGrid {
  std::complex<double> origin;
  double step = 1;
  int width = 1, height = 1;
};

/// The grid over the box [x0, x1] x [y0, y1] (the layout of `deform export coords -o FILE.exr`).
/// @param resolution  pixels along the longer side, >= 1
PictureGrid picture_grid(double x0, double x1, double y0, double y1, int resolution);

/// `deform export coords JOB -o DIR --function LIST [--frame F]`: for every j of LIST the files
/// DIR/k<j>_re.exr, DIR/k<j>_im.exr, DIR/k<j>_abs.exr over Omega (the grid of the cage's bounding
/// box), and with --frame, DIR/k<j>_re_frame<F>.exr, ... over g(Omega): the source images pushed
/// through the frame's map by the warp rasterizer (bilinear lookups; grid over the bounding box of
/// the mapped points), |k_j| there recomputed from the warped re and im.
/// @throws JobError at --function / --frame for an index or frame out of range
void export_planar_coord_pictures(const Job& job, StageCache& cache, const ExportRequest& request);

/// `deform export derivative JOB -o DIR [--frame F]`: DIR/abs_derivative_frame<F>.exr (|g'|) and
/// DIR/arg_derivative_frame<F>.exr (arg g' in (-pi, pi]) over Omega, for the job's first frame
/// without --frame. Grid points where g' is not finite (next to a cage vertex) are masked out.
/// @throws JobError at /method for a method that offers no derivative (PlanarMethod::derivative)
void export_planar_derivative(const Job& job, StageCache& cache, const ExportRequest& request);

}  // namespace deform
