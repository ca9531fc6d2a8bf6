#pragma once
// The skinned test assets of Debian's assimp-testmodels, read in place. A test needing one skips,
// saying so, when the package is not installed (tests/rig only).
#include <filesystem>
#include <string>

namespace rig_test {

inline const std::string kModels = "/usr/share/assimp/models/";

/// Full path of a model under /usr/share/assimp/models/, or "" when assimp-testmodels is absent.
inline std::string model(const std::string& rel) {
  const std::string p = kModels + rel;
  return std::filesystem::is_regular_file(p) ? p : std::string();
}

}  // namespace rig_test

/// Skip the current test (with a message) when the model is missing.
#define RIG_MODEL_OR_SKIP(var, rel)                                                          \
  const std::string var = rig_test::model(rel);                                              \
  if (var.empty()) {                                                                         \
    WARN("SKIPPED: " << rig_test::kModels << rel << " missing (Debian package assimp-testmodels)"); \
    return;                                                                                  \
  }
