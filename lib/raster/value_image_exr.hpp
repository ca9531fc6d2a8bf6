#pragma once
// One real function over a raster grid as a float OpenEXR file: the picture exports of planar jobs
// (`deform export coords -o DIR`: re, im, |k_j|; `deform export derivative`: |g'|, arg g').
#include <string>
#include <vector>

namespace deform {

/// Write a width x height real field as a float (32-bit) OpenEXR file with two channels: `Y`, the
/// value (not premultiplied: the value itself where mask > 0, 0 where mask is 0), and `mask`, the
/// coverage in [0, 1] (1 inside the shape, 0 outside, fractions at a rasterized silhouette). No
/// alpha channel, so that a viewer shows the values as they are. Deterministic and atomic like
/// write_exr.
///
/// @param path    target .exr file
/// @param width   field width, > 0
/// @param height  field height, > 0
/// @param value   width*height values, row-major, top row first
/// @param mask    width*height coverages
/// @throws RuntimeFailure if the sizes disagree, a covered value is not finite, or the write fails
void write_value_exr(const std::string& path, int width, int height, const std::vector<float>& value,
                     const std::vector<float>& mask);

}  // namespace deform
