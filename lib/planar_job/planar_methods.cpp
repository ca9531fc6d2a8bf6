// The registry of planar methods: one line per method. A method is one unit (planar_method.hpp);
// nothing outside its unit and this file knows its name.
#include "planar_job/planar_methods.hpp"

#include <memory>

#include "core/error.hpp"
#include "core/method_registry.hpp"
#include "job/method_fields.hpp"

namespace deform {

std::unique_ptr<PlanarMethod> make_cauchy_green_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_szego_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_p2p_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_mls_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_conformal_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_harmonic_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_riemann_method(PlanarMethodFields& fields);

namespace {

MethodRegistry<PlanarMethodMaker>& registry() {
  static MethodRegistry<PlanarMethodMaker> r({
      {"cauchy-green", make_cauchy_green_method},  // eq. 3.8
      {"szego", make_szego_method},                // 3.3.1
      {"p2p", make_p2p_method},                    // 3.3.2
      {"mls", make_mls_method},                    // Appendix A (Schaefer et al. 2006)
      {"conformal", make_conformal_method},        // chapter 4: angle prescription
      {"harmonic", make_harmonic_method},          // 4.9
      {"riemann", make_riemann_method},            // 4.10
  });
  return r;
}

}  // namespace

std::vector<std::string> planar_method_names() { return registry().names(); }

void register_planar_method(const char* name, PlanarMethodMaker make) { registry().add(name, make); }

std::unique_ptr<PlanarMethod> make_planar_method(const Job& job) {
  const PlanarJob& p = job.planar;
  PlanarMethodFields f{&job, method_fields(p.json, job.file, p.common_fields, "make_planar_method"), {}, {}};
  if (const auto keys = f.top.find("keys"))  // none: one frame and no key objects (require_keys)
    for (const JsonValue& e : keys->elements()) {
      f.keys.emplace_back(e);
      f.keys.back().find("frame");
      f.keys.back().find("interpolation");  // read by parse_planar into PlanarKey::interpolation
    }
  for (const PlanarKey& k : p.keys) {
    f.times.frames.push_back(k.frame);
    f.times.modes.push_back(k.interpolation);
  }
  const auto* entry = registry().find(p.method);
  if (!entry) f.top.get("method").fail("'" + p.method + "' is not one of: " + registry().name_list());
  std::unique_ptr<PlanarMethod> method = entry->make(f);
  for (const JsonObject& k : f.keys) k.finish();
  f.top.finish();
  return method;
}

}  // namespace deform
