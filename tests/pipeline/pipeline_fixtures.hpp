#pragma once
// Fixtures shared by the pipeline tests: the cylinder rig of data/skinning, a fresh folder per test
// under the build tree, and a job written there and loaded as `deform` would load it.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/atomic_file.hpp"
#include "job/job.hpp"

namespace deform_test {

inline const std::string kCyl = DEFORM_DATA "/skinning/cylinder";

/// An empty folder build/test-tmp/NAME (removed first if it exists).
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(DEFORM_BINARY_DIR) / "test-tmp" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// `j` written to DIR/job.json and loaded from there (relative paths resolve against DIR).
inline deform::Job write_and_load(const std::filesystem::path& dir, const nlohmann::json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(2));
  return deform::load_job(path);
}

}  // namespace deform_test
