#pragma once
// Scratch folders and small files for the mesh tests (nothing is committed: files are made here).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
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
    std::filesystem::create_directories((path / name).parent_path());
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
};

/// CGAL's demo meshes (Debian libcgal-demo, installed by scripts/install_deps.sh), extracted at test
/// time (never committed). Throws, failing the test with the reason, if the package or the mesh is missing:
/// a test whose data is absent must not pass.
inline std::string cgal_mesh(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(DEFORM_BINARY_DIR) / "test-tmp" / "cgal";
  const auto file = dir / "data" / "meshes" / name;
  if (!std::filesystem::exists(file)) {
    std::filesystem::create_directories(dir);
    const std::string cmd = "tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C '" + dir.string() +
                            "' data/meshes/" + name + " 2>/dev/null";
    if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(file))
      throw std::runtime_error("test data missing: " + name + " from /usr/share/doc/libcgal-dev/data.tar.gz "
                               "(Debian package libcgal-demo; run scripts/install_deps.sh)");
  }
  return file.string();
}

inline std::string data_file(const std::string& rel) { return std::string(DEFORM_DATA) + "/" + rel; }

}  // namespace deform_test
