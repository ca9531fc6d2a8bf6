// The registry of skeletal methods: one line per method. A method is one unit (skeletal_method.hpp);
// nothing outside its unit and this file knows its name.
#include "skeletal_job/skeletal_methods.hpp"

#include "core/error.hpp"
#include "core/method_registry.hpp"
#include "job/method_fields.hpp"

namespace deform {

std::unique_ptr<SkeletalMethod> make_poisson_method(SkeletalMethodFields& fields);
std::unique_ptr<SkeletalMethod> make_lbs_method(SkeletalMethodFields& fields);
std::unique_ptr<SkeletalMethod> make_dqs_method(SkeletalMethodFields& fields);
std::unique_ptr<SkeletalMethod> make_context_method(SkeletalMethodFields& fields);
std::unique_ptr<SkeletalMethod> make_psd_method(SkeletalMethodFields& fields);

namespace {

MethodRegistry<SkeletalMethodMaker>& registry() {
  static MethodRegistry<SkeletalMethodMaker> r({
      {"poisson", make_poisson_method},  // 2.3.2: log-blended face rotations, Poisson stitching (eq. 2.3)
      {"lbs", make_lbs_method},          // baseline: linear blend skinning with the harmonic weights
      {"dqs", make_dqs_method},          // baseline: dual quaternion skinning with the harmonic weights
      {"context", make_context_method},  // 2.3.3-2.5: examples blended by WPSD at anchor faces
      {"psd", make_psd_method},          // baseline (Fig. 2.5c, [LCF00]): rest-frame displacements, WPSD, LBS
  });
  return r;
}

}  // namespace

std::vector<std::string> skeletal_method_names() { return registry().names(); }

void register_skeletal_method(const char* name, SkeletalMethodMaker make) { registry().add(name, make); }

std::unique_ptr<SkeletalMethod> make_skeletal_method(const Job& job) {
  const SkeletalJob& s = job.skeletal;
  SkeletalMethodFields f{&job, method_fields(s.json, job.file, s.common_fields, "make_skeletal_method")};
  const auto* entry = registry().find(s.method);
  if (!entry) f.top.get("method").fail("'" + s.method + "' is not one of: " + registry().name_list());
  std::unique_ptr<SkeletalMethod> method = entry->make(f);
  f.top.finish();
  return method;
}

}  // namespace deform
