#include "job/json_reader.hpp"

#include <cmath>
#include <limits>

namespace deform {
namespace {
// JSON pointer escaping (RFC 6901) of an object key.
std::string escape_key(const std::string& k) {
  std::string out;
  for (char c : k) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}
std::string type_name(const nlohmann::json& j) { return j.type_name(); }
}  // namespace

std::string JsonValue::as_string() const {
  if (!j_->is_string()) fail("expected a string, found " + type_name(*j_));
  return j_->get<std::string>();
}

double JsonValue::as_number() const {
  if (!j_->is_number()) fail("expected a number, found " + type_name(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("expected a finite number");
  return v;
}

int JsonValue::as_int() const {
  if (!j_->is_number()) fail("expected an integer, found " + type_name(*j_));
  const double v = j_->get<double>();
  if (!std::isfinite(v) || v != std::floor(v)) fail("expected an integer, found " + j_->dump());
  if (std::abs(v) > std::numeric_limits<int>::max()) fail("integer out of range");
  return static_cast<int>(v);
}

bool JsonValue::as_bool() const {
  if (!j_->is_boolean()) fail("expected true or false, found " + type_name(*j_));
  return j_->get<bool>();
}

JsonValue JsonValue::at(size_t i) const {
  if (!j_->is_array()) fail("expected an array, found " + type_name(*j_));
  if (i >= j_->size()) fail("has " + std::to_string(j_->size()) + " elements, element " + std::to_string(i) + " is missing");
  return JsonValue((*j_)[i], file_, path_ + "/" + std::to_string(i));
}

std::vector<JsonValue> JsonValue::elements() const {
  if (!j_->is_array()) fail("expected an array, found " + type_name(*j_));
  std::vector<JsonValue> out;
  out.reserve(j_->size());
  for (size_t i = 0; i < j_->size(); ++i) out.emplace_back((*j_)[i], file_, path_ + "/" + std::to_string(i));
  return out;
}

std::vector<double> JsonValue::as_numbers(size_t n) const {
  if (!j_->is_array()) fail("expected an array of numbers, found " + type_name(*j_));
  if (n != 0 && j_->size() != n)
    fail("expected " + std::to_string(n) + " numbers, found " + std::to_string(j_->size()));
  std::vector<double> out;
  for (const JsonValue& e : elements()) out.push_back(e.as_number());
  return out;
}

JsonObject::JsonObject(const JsonValue& v) : v_(v) {
  if (!v.is_object()) v.fail("expected an object, found " + std::string(v.raw().type_name()));
}

bool JsonObject::has(const std::string& key) const { return v_.raw().contains(key); }

std::optional<JsonValue> JsonObject::find(const std::string& key) const {
  taken_.insert(key);
  auto it = v_.raw().find(key);
  if (it == v_.raw().end()) return std::nullopt;
  return JsonValue(*it, v_.file(), v_.path() + "/" + escape_key(key));
}

JsonValue JsonObject::get(const std::string& key) const {
  auto v = find(key);
  if (!v) throw JobError(v_.file(), v_.path() + "/" + escape_key(key), "required field is missing");
  return *v;
}

std::string JsonObject::get_string(const std::string& key, const std::string& fallback) const {
  auto v = find(key);
  return v ? v->as_string() : fallback;
}
double JsonObject::get_number(const std::string& key, double fallback) const {
  auto v = find(key);
  return v ? v->as_number() : fallback;
}
int JsonObject::get_int(const std::string& key, int fallback) const {
  auto v = find(key);
  return v ? v->as_int() : fallback;
}
bool JsonObject::get_bool(const std::string& key, bool fallback) const {
  auto v = find(key);
  return v ? v->as_bool() : fallback;
}

std::string JsonObject::get_choice(const std::string& key, const std::vector<std::string>& choices,
                                   const std::string& fallback) const {
  auto v = find(key);
  if (!v) {
    if (fallback.empty()) get(key);  // throws "required field is missing"
    return fallback;
  }
  const std::string s = v->as_string();
  for (const auto& c : choices)
    if (s == c) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  v->fail("'" + s + "' is not one of: " + list);
}

void JsonObject::finish() const {
  for (auto it = v_.raw().begin(); it != v_.raw().end(); ++it) {
    if (taken_.count(it.key())) continue;
    std::string list;
    for (const auto& k : taken_) list += (list.empty() ? "" : ", ") + k;
    throw JobError(v_.file(), v_.path() + "/" + escape_key(it.key()),
                   "unknown field (allowed here: " + list + ")");
  }
}

}  // namespace deform
