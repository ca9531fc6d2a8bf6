#include "core/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace deform {

void make_directories(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure("cannot create folder " + dir + ": " + ec.message());
}

void write_file_atomic(const std::string& path, const std::function<void(const std::string&)>& write) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  make_directories(target.parent_path().string());
  // Hidden temporary in the target folder: the rename is atomic on one file system, and a farm's
  // output scanner does not pick up `.name.tmp-PID-N`.
  const std::string tmp = (target.parent_path() / ("." + target.filename().string() + ".tmp-" +
                                                   std::to_string(::getpid()) + "-" +
                                                   std::to_string(counter++)))
                              .string();
  try {
    write(tmp);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeFailure("cannot move " + tmp + " into place as " + path + ": " + ec.message());
  }
}

void write_text_atomic(const std::string& path, const std::string& bytes) {
  write_file_atomic(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw RuntimeFailure("cannot write " + path);
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool ok = (n == bytes.size()) & (std::fclose(f) == 0);
    if (!ok) throw RuntimeFailure("cannot write " + path + " (disk full?)");
  });
}

std::string read_file_bytes(const std::string& path) {
  // One sized fread: a mesh or a cache file is read in a single pass, no stream copies.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "cannot open file");
  std::string bytes;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) bytes.resize(static_cast<size_t>(size));
    std::rewind(f);
  }
  const size_t n = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
  const bool bad = std::ferror(f) || n != bytes.size();
  std::fclose(f);
  if (bad) throw InputError(path, "cannot read file");
  return bytes;
}

}  // namespace deform
