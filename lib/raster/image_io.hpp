#pragma once
// The image I/O plugin, loaded on first use (raster/image_io_plugin.hpp): a process that never
// reads or writes an image never loads OpenImageIO.
#include <string>
#include <vector>

#include "raster/image_io_plugin.hpp"

namespace deform {

/// The places image_io_plugin() looks for libdeform_image_io.so, in order: the folder of the running
/// executable (/proc/self/exe: the build folder, or wherever deform is installed with the plugin
/// beside it), then the build tree this binary was built in; only $DEFORM_IMAGE_IO (a file) when set.
std::vector<std::string> image_io_plugin_candidates();

/// The plugin, opened once per process (thread-safe).
/// @throws RuntimeFailure naming every place tried and why each failed (exit 1: an installation
///         problem, not the job's)
const ImageIoPlugin& image_io_plugin();

}  // namespace deform
