#pragma once
// Typed reading of a JSON job with the JSON path of every value, so that each mistake is reported as
// `job.json: /examples/2/pose: expected a string`, and unknown fields are refused (typos must not pass).
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace deform {

/// A JSON value with its location (file and JSON pointer path).
class JsonValue {
 public:
  JsonValue(const nlohmann::json& j, std::string file, std::string path)
      : j_(&j), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& raw() const { return *j_; }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& message) const { throw JobError(file_, path_, message); }

  std::string as_string() const;
  double as_number() const;        ///< finite number; NaN/inf are refused
  int as_int() const;              ///< integral number within int range
  bool as_bool() const;
  bool is_object() const { return j_->is_object(); }
  bool is_array() const { return j_->is_array(); }
  bool is_string() const { return j_->is_string(); }
  size_t size() const { return j_->size(); }
  JsonValue at(size_t i) const;    ///< array element; refuses out of range
  std::vector<JsonValue> elements() const;  ///< array elements; refuses a non-array
  /// A fixed-length array of numbers, e.g. a point [x, y]. @param n expected length (0 = any)
  std::vector<double> as_numbers(size_t n = 0) const;

 private:
  const nlohmann::json* j_;
  std::string file_, path_;
};

/// A JSON object whose fields are taken one by one; finish() refuses any field not taken.
class JsonObject {
 public:
  explicit JsonObject(const JsonValue& v);
  bool has(const std::string& key) const;
  JsonValue get(const std::string& key) const;  ///< required field
  std::optional<JsonValue> find(const std::string& key) const;  ///< optional field
  std::string get_string(const std::string& key) const { return get(key).as_string(); }
  std::string get_string(const std::string& key, const std::string& fallback) const;
  double get_number(const std::string& key, double fallback) const;
  int get_int(const std::string& key, int fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  /// A string field restricted to `choices`.
  std::string get_choice(const std::string& key, const std::vector<std::string>& choices,
                         const std::string& fallback) const;
  /// @throws JobError naming the first unknown field and the fields that are allowed
  void finish() const;
  const JsonValue& value() const { return v_; }
  /// The fields taken so far (read or looked for).
  const std::set<std::string>& taken() const { return taken_; }

 private:
  JsonValue v_;
  mutable std::set<std::string> taken_;
};

}  // namespace deform
