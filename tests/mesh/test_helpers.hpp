#pragma once
// Scratch folders and small files for the mesh tests (nothing is committed: files are made here).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace deform_test {

/// A fresh folder under the build tree, removed at exit of the scope.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name) {
    path = std::filesystem::path(DEFORM_BINARY_DIR) / "test-tmp" / name;
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
};

inline std::string shared(const std::string& rel) { return std::string(DEFORM_SHARED_DATA) + "/" + rel; }

}  // namespace deform_test
