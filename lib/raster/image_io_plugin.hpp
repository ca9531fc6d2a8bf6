#pragma once
// The interface of the image I/O plugin, libdeform_image_io.so (plugins/image_io/): OpenImageIO,
// the reader and writer of every image format (docs/DESIGN.md section 6), loaded with dlopen only
// when a job reads or writes an image (image_io.hpp). Linking it into deform cost every process
// ~0.4 s of start-up in OpenImageIO's dependency chain (libopenvdb's static initialisers, gdal, ...),
// which a skeletal task, a mesh diff or `validate` never uses (docs/PERFORMANCE.md, "Process start").
// Host and plugin are built together from this header; the plugin reports no deform errors: it
// returns a status and OpenImageIO's message, and the host throws (raster/image.cpp, exr_file.cpp,
// diff/image_diff.cpp), so the messages and exit codes stay in one place.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "raster/exr_file.hpp"

namespace deform {

/// Bumped whenever this header changes: a plugin of another version is not used.
constexpr int kImageIoPluginVersion = 3;

/// An image as OpenImageIO stores it: float channels of the data window, interleaved.
struct StoredImage {
  int width = 0, height = 0, channels = 0, x = 0, y = 0;        ///< data window
  int full_width = 0, full_height = 0, full_x = 0, full_y = 0;  ///< display window
  int alpha_channel = -1;                                      ///< OIIO's alpha channel, -1 none
  std::vector<std::string> channel_names;                      ///< OIIO's names, one per channel
  bool deep = false;                                           ///< a deep image (then no pixels read)
  bool unassociated = false;                                   ///< the values are unassociated alpha
  std::vector<float> data;                                     ///< width * height * channels
};

enum class ImageIoStatus { kOk, kOpenFailed, kReadFailed };

/// A block of rows for the EXR writer: float channels at the strides given (bytes), or contiguous halfs.
struct ExrRows {
  const void* data = nullptr;
  bool half = false;
  long xstride = 0, ystride = 0;  ///< for float rows
};

struct ImageIoPlugin {
  int version = kImageIoPluginVersion;
  /// ImageInput of `path` with oiio:UnassociatedAlpha asked for. The pixels are read only for an image
  /// that is not deep and has a positive data and display window.
  /// @param why  OpenImageIO's message on failure (perhaps empty)
  ImageIoStatus (*read_stored)(const std::string& path, StoredImage& out, std::string& why);
  /// ImageBuf read of subimage 0 as float (deform diff's reader: OpenImageIO's default alpha handling).
  /// kOpenFailed: the read failed; kReadFailed: get_pixels failed.
  ImageIoStatus (*read_buffer)(const std::string& path, StoredImage& out, std::string& why);
  /// Write a scanline OpenEXR file to `path` (the host's temporary: the format is named, not guessed).
  /// @param exr_threads  OpenEXR's global pool size
  /// @param block_rows   rows per rows() call
  /// @param rows         rows(begin, end): the data of rows [begin, end) of the data window
  /// @return "" or the reason of the failure
  std::string (*write_exr)(const std::string& path, const ExrLayout& layout, int exr_threads, int block_rows,
                           const std::function<ExrRows(int, int)>& rows);
  /// Write an 8-bit RGBA PNG to `path` (the host's temporary: the format is named, not guessed), with
  /// fixed settings and no metadata that varies (no time, no software name), so equal pixels give
  /// equal bytes.
  /// @param channels  3 (RGB) or 4 (RGBA, unassociated alpha)
  /// @param pixels    width * height * channels bytes, row-major, top row first
  /// @param level     zlib compression level 0..9
  /// @return "" or the reason of the failure
  std::string (*write_png)(const std::string& path, int width, int height, int channels, const std::uint8_t* pixels,
                           int level);
  /// Draw `text` into an 8-bit RGBA buffer in place, with OpenImageIO's render_text (FreeType), on one
  /// thread. The glyphs are blended over the pixels with `colour` (4 floats in [0, 1]).
  /// @param rgba       width * height * 4 bytes, as for write_png
  /// @param x, y       the left end of the text's baseline, in pixels
  /// @param font_size  pixels
  /// @param font_file  a TrueType file (a path: the machine's font configuration is not consulted)
  /// @return "" or the reason of the failure (a missing or unreadable font among them)
  std::string (*render_text)(std::uint8_t* rgba, int width, int height, int x, int y, const std::string& text,
                             int font_size, const std::string& font_file, const float* colour);
};

}  // namespace deform

/// The plugin's one entry point, looked up by dlsym.
extern "C" const deform::ImageIoPlugin* deform_image_io_plugin();
