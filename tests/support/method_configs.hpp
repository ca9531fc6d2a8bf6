#pragma once
// The example jobs of configs/ by kind and method. Every registered method ships at least one (the
// configs are the documentation of the methods), and the registries' conformance tests run each
// method through the smallest of its jobs: a new method inherits the tests by adding its config.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/configs.hpp"

namespace deform_test {

/// The config in configs/ of `kind` and `method` whose main input (rest mesh, image, mesh) is the
/// smallest file; "" if no config uses the method. A config whose input is missing counts as the
/// largest, so that it is chosen only when it is the method's one config (its load then names the
/// missing file and the command that makes it).
inline std::string smallest_method_config(const std::string& kind, const std::string& method) {
  namespace fs = std::filesystem;
  std::string best;
  std::uintmax_t best_size = 0;
  for (const fs::path& config : config_jobs()) {
    const nlohmann::json j = read_json(config);
    const std::string default_method = kind == "skeletal" ? "poisson" : "cauchy-green";
    if (j.value("kind", "") != kind || j.value("method", default_method) != method) continue;
    if (j.contains("rig")) continue;  // rig jobs (assimp-testmodels characters): tests/rig, tests/cli
    std::uintmax_t size = 0;
    for (const char* field : {"rest", "image", "mesh"})
      if (j.contains(field) && j[field].is_string()) {
        const fs::path given(j[field].get<std::string>());
        const fs::path p = given.is_absolute() ? given : config.parent_path() / given;
        std::error_code ec;
        size = fs::exists(p, ec) ? fs::file_size(p, ec) : UINTMAX_MAX;
      }
    // config_jobs() is in name order: ties (no input file: a cage-only job) go to the first.
    if (best.empty() || size < best_size) {
      best = config.string();
      best_size = size;
    }
  }
  return best;
}

}  // namespace deform_test
