#pragma once
// The data files tests read that the repository does not carry: images and meshes of installed Debian
// packages, and files data-gen/ makes. A test whose data is absent must fail, naming the file and what
// provides it, never pass silently (a missing image read as empty bytes would make a robustness test
// exercise nothing).
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "support/scratch.hpp"

namespace deform_test {

/// Folder of the Debian python3-skimage test images (read in place, never copied into the repo).
inline const std::string kSkimageDir = "/usr/lib/python3/dist-packages/skimage/data/";

/// `path`, a file an installed package provides.
///
/// @param path     absolute path of the file
/// @param package  the Debian package that installs it
/// @throws std::runtime_error (failing the test) naming the file and the package if it is absent
inline std::string package_file(const std::string& path, const std::string& package) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("test data missing: " + path + " (Debian package " + package +
                             "; run scripts/install_deps.sh)");
  return path;
}

/// The skimage test image NAME (e.g. "horse.png"); throws if python3-skimage is not installed.
inline std::string skimage_image(const std::string& name) {
  return package_file(kSkimageDir + name, "python3-skimage");
}

/// A mesh of CGAL's demo data (Debian libcgal-demo), extracted from its tarball into a scratch folder
/// of this process (never committed, removed at exit).
///
/// @param name  file name under data/meshes/ of the tarball, e.g. "elephant.off"
/// @throws std::runtime_error (failing the test) if the package or the mesh is missing
inline std::string cgal_mesh(const std::string& name) {
  static const ScratchDir dir("cgal-data");
  const std::string tarball = package_file("/usr/share/doc/libcgal-dev/data.tar.gz", "libcgal-demo");
  const std::filesystem::path file = dir / "data" / "meshes" / name;
  if (!std::filesystem::exists(file)) {
    const std::string cmd = "tar xzf " + tarball + " -C '" + dir.string() + "' data/meshes/" + name + " 2>/dev/null";
    if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(file))
      throw std::runtime_error("test data missing: data/meshes/" + name + " in " + tarball +
                               " (Debian package libcgal-demo; run scripts/install_deps.sh)");
  }
  return file.string();
}

/// A file of the repository's data/ folder (committed; its absence means a broken checkout).
///
/// @param rel  path under data/, e.g. "skinning/hand/rest.obj"
/// @throws std::runtime_error if it is absent
inline std::string data_file(const std::string& rel) {
  const std::string path = std::string(DEFORM_DATA) + "/" + rel;
  if (!std::filesystem::exists(path)) throw std::runtime_error("test data missing: " + path + " (committed under data/)");
  return path;
}

}  // namespace deform_test
