#pragma once
// Every output is written to a temporary name in its target folder and renamed into place, so that a
// killed farm task leaves no half-written frame (DESIGN.md section 4).
#include <functional>
#include <string>

namespace deform {

/// Write `path` atomically: `write(tmp)` fills a temporary file in the same folder (created if
/// missing), which is then renamed onto `path`. If `write` throws, the temporary is removed and the
/// exception propagates; `path` is untouched.
///
/// @param path   final file name
/// @param write  callback that writes the whole file to the temporary name it is given
/// @throws RuntimeFailure if the folder cannot be created or the rename fails
void write_file_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write);

/// Write `bytes` to `path` atomically (see write_file_atomic).
void write_text_atomic(const std::string& path, const std::string& bytes);

/// Read a whole file into a string. @throws InputError naming the file if it cannot be read.
std::string read_file_bytes(const std::string& path);

/// Create `dir` and its parents if missing. @throws RuntimeFailure
void make_directories(const std::string& dir);

}  // namespace deform
