#pragma once
// The example jobs of configs/ by kind and method. Every registered method ships at least one (the
// configs are the documentation of the methods), and the registries' conformance tests run each
// method through the smallest of its jobs: a new method inherits the tests by adding its config.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace deform_test {

/// A JSON file, parsed.
inline nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

/// The config in configs/ of `kind` and `method` whose main input (rest mesh, image, mesh) is the
/// smallest file; "" if no config uses the method. A config whose input is missing counts as the
/// largest, so that it is chosen only when it is the method's one config (its load then names the
/// missing file and the command that makes it).
inline std::string smallest_method_config(const std::string& kind, const std::string& method) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(DEFORM_SOURCE_DIR) / "configs";
  std::string best;
  std::uintmax_t best_size = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".json" || entry.path().filename() == "schema.json") continue;
    std::ifstream in(entry.path());
    const nlohmann::json j = nlohmann::json::parse(in);
    const std::string default_method = kind == "skeletal" ? "poisson" : "cauchy-green";
    if (j.value("kind", "") != kind || j.value("method", default_method) != method) continue;
    std::uintmax_t size = 0;
    for (const char* field : {"rest", "image", "mesh"})
      if (j.contains(field) && j[field].is_string()) {
        std::error_code ec;
        const fs::path p = fs::path(j[field].get<std::string>()).is_absolute() ? fs::path(j[field].get<std::string>())
                                                                                : dir / j[field].get<std::string>();
        size = fs::exists(p, ec) ? fs::file_size(p, ec) : UINTMAX_MAX;
      }
    // Ties (no input file: a cage-only job) go to the first in name order, for a stable choice.
    if (best.empty() || size < best_size || (size == best_size && entry.path().string() < best)) {
      best = entry.path().string();
      best_size = size;
    }
  }
  return best;
}

}  // namespace deform_test
