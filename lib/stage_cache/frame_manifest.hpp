#pragma once
// How `--skip-existing` tells a complete frame from an incomplete one (docs/FARM.md). Frames are
// renamed into place whole, so an incomplete file is one damaged after the fact: truncated or emptied
// by hand, a directory at its path, a copy cut short. When a frame's outputs are written, a small
// manifest entry records each file's size and content hash in the stage cache folder
// (`CACHE/frames/<hash of the output path>`); a file counts as done only if it is a regular file
// whose size and hash match its entry. Format-independent (OBJ, PLY, EXR alike), one entry per file
// (no shared file between farm tasks), and the check costs one read of the file.
#include <string>

namespace deform {

/// The manifest entry of `output` in `cache_dir`.
std::string frame_manifest_file(const std::string& cache_dir, const std::string& output);

/// Record `output` (just written, complete) in the manifest. @throws RuntimeFailure if it cannot be read
void record_frame_output(const std::string& cache_dir, const std::string& output);

/// True if `output` is complete: a regular file matching its manifest entry. Without a cache folder
/// (caching disabled) the check is weaker: a non-empty regular file.
bool frame_output_complete(const std::string& cache_dir, const std::string& output);

}  // namespace deform
