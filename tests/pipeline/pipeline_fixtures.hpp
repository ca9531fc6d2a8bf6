#pragma once
// Fixtures shared by the pipeline tests: the cylinder rig of data/skinning, and a job written into a
// scratch folder (tests/support/scratch.hpp) and loaded as `deform` would load it.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/atomic_file.hpp"
#include "job/job.hpp"
#include "support/scratch.hpp"

namespace deform_test {

inline const std::string kCyl = DEFORM_DATA "/skinning/cylinder";

/// `j` written to DIR/job.json and loaded from there (relative paths resolve against DIR).
inline deform::Job write_and_load(const std::filesystem::path& dir, const nlohmann::json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(2));
  return deform::load_job(path);
}

}  // namespace deform_test
