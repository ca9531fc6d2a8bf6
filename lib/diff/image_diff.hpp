#pragma once
// Image comparison figures of `deform diff`, the same as OpenImageIO's idiff reports.
#include <string>
#include <vector>

namespace deform {

/// How image B differs from image A, per channel value: error e = |b - a|.
struct ImageDiff {
  int width_a = 0, height_a = 0, channels_a = 0;
  int width_b = 0, height_b = 0, channels_b = 0;
  bool size_equal = false;      ///< same display window
  bool channels_equal = false;  ///< same channel count
  long pixels = 0;              ///< width * height (0 if the sizes differ)
  double mean = 0;              ///< mean of e over all pixels and channels
  double rms = 0;               ///< sqrt of the mean of e^2
  /// 20 log10(peak / rms) with peak = max(1, largest value of A or B), as OIIO's compare (so HDR
  /// images are measured against their own range); +inf for identical images
  double psnr = 0;
  double max = 0;                                ///< largest e
  int max_x = -1, max_y = -1, max_channel = -1;  ///< where it is (image coordinates, channel index)
  long warn_count = 0;                           ///< pixels with any channel's e > warn threshold
  long fail_count = 0;                           ///< pixels with any channel's e > fail threshold
  long nan_count = 0;  ///< values that are NaN/inf in one image but not identically in the other
};

/// Compare two pixel arrays of the same shape (interleaved channels, rows top to bottom).
///
/// A value non-finite in one image and not identical in the other counts as a failing value (in
/// warn_count, fail_count and nan_count) and is left out of mean, RMS and max.
///
/// @param a, b      width * height * channels floats
/// @param width, height, channels  shape of both
/// @param warn      warning threshold on e
/// @param fail      failure threshold on e
/// @param x0, y0    image coordinates of the first pixel (the data window's origin)
ImageDiff diff_pixels(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
                      int channels, double warn, double fail, int x0 = 0, int y0 = 0);

/// Read two images with OpenImageIO (all channels as float; subimage 0, mip 0) and compare them.
/// Images with the same display window but different data windows (EXR) are compared over the
/// union of the data windows, a pixel outside an image's data window being 0 there. Images of
/// different display window (size) or channel count are not compared pixel by pixel:
/// size_equal/channels_equal say so, and the figures stay 0. Reported widths and heights are those
/// of the display windows; `pixels` counts the compared window.
///
/// @param path_a  reference image
/// @param path_b  image to compare
/// @param warn    warning threshold on e
/// @param fail    failure threshold on e
/// @throws InputError naming the file if either cannot be read
ImageDiff diff_images(const std::string& path_a, const std::string& path_b, double warn, double fail);

/// The absolute-difference image of two images, as OpenImageIO's `idiff -o D -abs [-scale K] A B`
/// writes it: per channel value scale * |b - a|, over the window diff_images compares (the union of
/// the data windows, a pixel outside an image's data window being 0 there), channel names of A.
struct DifferenceImage {
  int width = 0, height = 0, x = 0, y = 0;  ///< data window (the compared window)
  int full_width = 0, full_height = 0;      ///< display window of A (and of B)
  std::vector<std::string> channel_names;   ///< A's channel names
  int alpha_channel = -1;                   ///< A's alpha channel, -1 none
  std::vector<float> data;                  ///< width * height * channels, interleaved
};

/// Read two images (as diff_images does) and form their difference image. Non-finite differences
/// (NaN or inf in one image) stay as the float arithmetic gives them, as idiff's do.
///
/// @param path_a, path_b  reference image and image to compare
/// @param scale           factor of every difference (idiff -scale), finite
/// @throws InputError naming a file that cannot be read, or both files when their display windows
///         or channel counts differ (diff_images' FAIL: there is no pixel-by-pixel difference)
DifferenceImage difference_image(const std::string& path_a, const std::string& path_b, double scale = 1.0);

}  // namespace deform
