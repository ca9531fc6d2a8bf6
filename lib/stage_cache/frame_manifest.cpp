#include "stage_cache/frame_manifest.hpp"

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/content_hash.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

std::string absolute_path(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? fs::path(p) : a).lexically_normal().string();
}

// `deform-frame 1`, the output's absolute path, then `SIZE HASH`.
std::string manifest_text(const std::string& output, const std::string& bytes) {
  return "deform-frame 1\n" + absolute_path(output) + "\n" + std::to_string(bytes.size()) + " " +
         ContentHash().add(bytes.data(), bytes.size()).hex() + "\n";
}

}  // namespace

std::string frame_manifest_file(const std::string& cache_dir, const std::string& output) {
  return (fs::path(cache_dir) / "frames" / ContentHash().add(std::string_view(absolute_path(output))).hex()).string();
}

void record_frame_output(const std::string& cache_dir, const std::string& output) {
  if (cache_dir.empty()) return;
  std::string bytes;
  try {
    bytes = read_file_bytes(output);
  } catch (const Error& e) {
    throw RuntimeFailure(std::string("cannot read back the frame just written: ") + e.what());
  }
  write_text_atomic(frame_manifest_file(cache_dir, output), manifest_text(output, bytes));
}

bool frame_output_complete(const std::string& cache_dir, const std::string& output) {
  std::error_code ec;
  if (!fs::is_regular_file(output, ec)) return false;
  const auto size = fs::file_size(output, ec);
  if (ec || size == 0) return false;
  if (cache_dir.empty()) return true;
  std::string entry, bytes;
  try {
    entry = read_file_bytes(frame_manifest_file(cache_dir, output));
    // Compare the size first: a truncated file is refused without reading it.
    const std::string expected_size = "\n" + std::to_string(size) + " ";
    if (entry.find(expected_size) == std::string::npos) return false;
    bytes = read_file_bytes(output);
  } catch (const Error&) {
    return false;
  }
  return entry == manifest_text(output, bytes);
}

}  // namespace deform
