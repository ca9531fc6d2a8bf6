#pragma once
// A registry of methods by name, the one idiom of both method families (skeletal_job/skeletal_methods.cpp,
// planar_job/planar_methods.cpp): an ordered table of (name, maker), looked up by the name a job gives.
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace deform {

template <class Maker>
class MethodRegistry {
 public:
  struct Entry {
    const char* name;
    Maker make;
  };

  explicit MethodRegistry(std::vector<Entry> entries) : entries_(std::move(entries)) {}

  /// The entry named `name`, or nullptr.
  const Entry* find(const std::string& name) const {
    for (const Entry& e : entries_)
      if (name == e.name) return &e;
    return nullptr;
  }

  /// The names in registry order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Entry& e : entries_) out.emplace_back(e.name);
    return out;
  }

  /// The names as a message lists them: "a, b, c".
  std::string name_list() const {
    std::string list;
    for (const Entry& e : entries_) list += (list.empty() ? "" : ", ") + std::string(e.name);
    return list;
  }

  /// Adds an entry at the end. @throws InternalError for a name already registered
  void add(const char* name, Maker make) {
    if (find(name)) throw InternalError("MethodRegistry::add", std::string("method '") + name + "' is registered twice");
    entries_.push_back({name, make});
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace deform
