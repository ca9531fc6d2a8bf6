#include "farm/report_merge.hpp"

#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace deform {
namespace {

// Solved (2) over failed (1) over skipped (0): a retry that solved a frame wins.
int rank(const nlohmann::json& entry) {
  if (entry.contains("error")) return 1;
  if (entry.value("skipped", false)) return 0;
  return 2;
}

}  // namespace

nlohmann::json merge_reports(const std::vector<std::string>& files) {
  if (files.empty()) throw InputError("", "report merge: no reports given");
  nlohmann::json merged;
  std::map<int, nlohmann::json> frames;
  for (const std::string& file : files) {
    nlohmann::json r;
    try {
      r = nlohmann::json::parse(read_file_bytes(file));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file, std::string("is not JSON: ") + e.what());
    }
    if (!r.is_object() || !r.contains("job") || !r["job"].is_string() || !r.contains("frames") || !r["frames"].is_array())
      throw InputError(file, "is not a deform report (it needs \"job\" and a \"frames\" array)");
    if (merged.empty()) {
      merged["tool"] = r.value("tool", "");
      merged["job"] = r["job"];
      merged["kind"] = r.value("kind", "");
    } else if (merged["job"] != r["job"]) {
      throw InputError(file, "is a report of " + r["job"].get<std::string>() + ", not of " +
                                 merged["job"].get<std::string>() + " like " + files.front());
    }
    if (!merged.contains("precompute") && r.contains("precompute")) merged["precompute"] = r["precompute"];
    for (size_t i = 0; i < r["frames"].size(); ++i) {
      const nlohmann::json& e = r["frames"][i];
      if (!e.is_object() || !e.contains("frame") || !e["frame"].is_number_integer())
        throw InputError(file, "/frames/" + std::to_string(i) + " has no integer \"frame\"");
      const int f = e["frame"].get<int>();
      auto it = frames.find(f);
      if (it == frames.end() || rank(e) > rank(it->second)) frames[f] = e;
    }
  }
  merged["merged_from"] = files;
  int written = 0, skipped = 0, failed = 0;
  nlohmann::json list = nlohmann::json::array();
  for (auto& [f, e] : frames) {
    const int k = rank(e);
    written += k == 2;
    failed += k == 1;
    skipped += k == 0;
    list.push_back(std::move(e));
  }
  merged["summary"] = {{"frames", frames.size()}, {"written", written}, {"skipped", skipped}, {"failed", failed}};
  merged["frames"] = std::move(list);
  return merged;
}

}  // namespace deform
