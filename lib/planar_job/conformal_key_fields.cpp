#include "planar_job/conformal_key_fields.hpp"

#include <cmath>

namespace deform {

std::vector<double> read_tensions(JsonObject& key) {
  std::vector<double> t;
  if (auto tv = key.find("tension")) {
    for (const JsonValue& e : tv->elements()) {
      if (e.raw().is_null()) {
        t.push_back(INFINITY);  // straight
        continue;
      }
      const double x = e.as_number();
      if (x < 0) e.fail("expected a tension >= 0 (or null: a straight edge)");
      t.push_back(x);
    }
  }
  return t;
}

HandleKey read_handle_key(JsonObject& key, size_t singular_count) {
  HandleKey hk;
  const JsonValue hv = key.get("handles");
  for (const JsonValue& e : hv.elements()) {
    JsonObject ho(e);
    hk.vertex.push_back(ho.get("vertex").as_int());
    hk.rotate.push_back(ho.get_number("rotate", 0));
    hk.open.push_back(ho.get_number("open", 0));
    hk.paths.push_back(e.path());
    ho.finish();
  }
  if (hk.vertex.size() > singular_count)
    hv.fail("has " + std::to_string(hk.vertex.size()) + " handles (two angles each); there are " +
            std::to_string(singular_count) + " singular vertices");
  return hk;
}

}  // namespace deform
