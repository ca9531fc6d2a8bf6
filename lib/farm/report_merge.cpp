#include "farm/report_merge.hpp"

#include <climits>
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

// The report as JSON, its nesting bounded: the merge copies entries recursively, so a hostile
// 300,000-deep array would overflow the stack (deform's reports nest a few levels).
nlohmann::json parse_report(const std::string& file) {
  const std::string bytes = read_file_bytes(file);
  const nlohmann::json::parser_callback_t bounded = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
    if (depth > kMaxReportDepth)
      throw InputError(file, "nests arrays or objects deeper than " + std::to_string(kMaxReportDepth) +
                                 " levels: not a deform report");
    return true;
  };
  try {
    return nlohmann::json::parse(bytes, bounded);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, std::string("is not JSON: ") + e.what());
  }
}

// A field that must have one JSON type where present: refused naming the file and its JSON path.
void require_type(const std::string& file, const nlohmann::json& parent, const char* key, const std::string& at,
                  bool (nlohmann::json::*is)() const noexcept, const char* expected) {
  auto it = parent.find(key);
  if (it != parent.end() && !((*it).*is)())
    throw InputError(file, at + "/" + key + ": must be " + expected + ", not " + std::string(it->type_name()));
}

// One frame entry checked: an object whose `frame` is an integer within int, `skipped` a boolean
// and `error` a string where present. @return its frame
int checked_frame(const std::string& file, const nlohmann::json& e, const std::string& at) {
  if (!e.is_object() || !e.contains("frame") || !e["frame"].is_number_integer())
    throw InputError(file, at + " has no integer \"frame\"");
  const nlohmann::json& f = e["frame"];
  const bool fits = f.is_number_unsigned() ? f.get<unsigned long long>() <= static_cast<unsigned long long>(INT_MAX)
                                           : f.get<long long>() >= INT_MIN && f.get<long long>() <= INT_MAX;
  if (!fits) throw InputError(file, at + "/frame: " + f.dump() + " is not a frame number (outside int)");
  require_type(file, e, "skipped", at, &nlohmann::json::is_boolean, "true or false");
  require_type(file, e, "error", at, &nlohmann::json::is_string, "a string");
  return f.get<int>();
}

// The report's top level checked: an object with a string `job`, a `frames` array, and `tool` and
// `kind` strings where present.
void check_report(const std::string& file, const nlohmann::json& r) {
  if (!r.is_object() || !r.contains("job") || !r["job"].is_string() || !r.contains("frames") || !r["frames"].is_array())
    throw InputError(file, "is not a deform report (it needs \"job\" and a \"frames\" array)");
  require_type(file, r, "tool", "", &nlohmann::json::is_string, "a string");
  require_type(file, r, "kind", "", &nlohmann::json::is_string, "a string");
}

}  // namespace

nlohmann::json merge_reports(const std::vector<std::string>& files) {
  if (files.empty()) throw InputError("", "report merge: no reports given");
  nlohmann::json merged;
  std::map<int, nlohmann::json> frames;
  for (const std::string& file : files) {
    const nlohmann::json r = parse_report(file);
    check_report(file, r);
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
      const int f = checked_frame(file, e, "/frames/" + std::to_string(i));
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
