#pragma once
// Scratch folders for tests: a unique empty folder outside the source and build trees, removed with
// everything in it at the end of its scope, so that no test writes into the checkout and two runs
// of the suite (or two test executables under `ctest -j`) never share a folder.
#include <stdlib.h>  // mkdtemp

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace deform_test {

/// A fresh folder $TMPDIR/deform-test-NAME-XXXXXX (/tmp without TMPDIR). It is removed when the
/// object is destroyed, unless the environment sets DEFORM_TEST_KEEP=1 (its path is then printed, to
/// look at the files of a failing test). It converts to the folder's path, and `dir / "a/b"` is a
/// path inside it.
class ScratchDir {
 public:
  /// @param name  a readable part of the folder's name (any '/' becomes '-'); unique or not, the
  ///              folder is new
  explicit ScratchDir(const std::string& name) {
    std::string stem = name;
    for (char& c : stem)
      if (c == '/') c = '-';
    std::string tmpl = (std::filesystem::temp_directory_path() / ("deform-test-" + stem + "-XXXXXX")).string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw std::runtime_error("cannot make a scratch folder " + tmpl);
    path_ = buf.data();
  }
  ~ScratchDir() {
    const char* keep = std::getenv("DEFORM_TEST_KEEP");
    if (keep && std::string(keep) == "1") {
      std::fprintf(stderr, "kept scratch folder %s\n", path_.string().c_str());
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }
  std::filesystem::path operator/(const std::filesystem::path& rel) const { return path_ / rel; }
  std::string string() const { return path_.string(); }

  /// The path of `rel` inside the folder, as a string.
  std::string file(const std::string& rel) const { return (path_ / rel).string(); }

  /// Write `bytes` to `rel` inside the folder (its parent folders made); returns its path.
  std::string write(const std::string& rel, const std::string& bytes) const {
    const std::filesystem::path p = path_ / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + p.string());
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

/// A folder for data that must outlive one scope (shared by test cases, or written by a child
/// process): TMPDIR/deform-test-NAME-B, outside the source and build trees, where B is a hash of the
/// folder of the running test executable, so that the suites of two build trees running at once
/// (two checkouts, a Release and a sanitizer build) never share it. Not created or emptied.
inline std::filesystem::path test_tmp_dir(const std::string& name) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const size_t build = std::hash<std::string>{}(ec ? std::string() : exe.parent_path().string());
  char tag[20];
  std::snprintf(tag, sizeof tag, "%08zx", build & 0xffffffffu);
  return std::filesystem::temp_directory_path() / ("deform-test-" + name + "-" + tag);
}

/// test_tmp_dir(name), emptied and created.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = test_tmp_dir(name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace deform_test
