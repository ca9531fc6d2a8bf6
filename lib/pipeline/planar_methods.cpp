// The registry of planar methods: one line per method. A method is one unit (planar_method.hpp);
// nothing outside this file knows the names.
#include <functional>
#include <memory>

#include "core/error.hpp"
#include "pipeline/planar_method.hpp"

namespace deform {

std::unique_ptr<PlanarMethod> make_cauchy_green_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_szego_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_p2p_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_mls_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_conformal_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_harmonic_method(PlanarMethodFields& fields);
std::unique_ptr<PlanarMethod> make_riemann_method(PlanarMethodFields& fields);

namespace {

struct Entry {
  const char* name;
  std::unique_ptr<PlanarMethod> (*make)(PlanarMethodFields&);
};

const std::vector<Entry>& registry() {
  static const std::vector<Entry> r = {
      {"cauchy-green", make_cauchy_green_method},  // eq. 3.8
      {"szego", make_szego_method},                // 3.3.1
      {"p2p", make_p2p_method},                    // 3.3.2
      {"mls", make_mls_method},                    // Appendix A (Schaefer et al. 2006)
      {"conformal", make_conformal_method},        // chapter 4: angle prescription
      {"harmonic", make_harmonic_method},          // 4.9
      {"riemann", make_riemann_method},            // 4.10
  };
  return r;
}

}  // namespace

std::vector<std::string> planar_method_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

std::unique_ptr<PlanarMethod> make_planar_method(const Job& job) {
  const PlanarJob& p = job.planar;
  if (!p.json) throw JobError(job.file, "", "not a planar job");
  PlanarMethodFields f{&job, JsonObject(JsonValue(*p.json, job.file, "")), {}, {}};
  for (const std::string& name : p.common_fields) f.top.find(name);  // read by the job parser
  const JsonValue keys = f.top.get("keys");
  for (const JsonValue& e : keys.elements()) {
    f.keys.emplace_back(e);
    f.keys.back().find("frame");
  }
  for (const PlanarKey& k : p.keys) f.frames.push_back(k.frame);
  const Entry* entry = nullptr;
  for (const Entry& e : registry())
    if (p.method == e.name) entry = &e;
  if (!entry) {
    std::string list;
    for (const Entry& e : registry()) list += (list.empty() ? "" : ", ") + std::string(e.name);
    f.top.get("method").fail("'" + p.method + "' is not one of: " + list);
  }
  std::unique_ptr<PlanarMethod> method = entry->make(f);
  for (const JsonObject& k : f.keys) k.finish();
  f.top.finish();
  return method;
}

CoordinateField field_on_grid(const Cage& cage, std::complex<double> origin, double step, int width, int height,
                              const std::function<Eigen::VectorXcd(const Eigen::VectorXcd&)>& values) {
  CoordinateField field;
  field.width = width;
  field.height = height;
  Eigen::VectorXcd grid(static_cast<Eigen::Index>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      grid[static_cast<Eigen::Index>(y) * width + x] = origin + step * std::complex<double>(x, y);
  field.valid = inside_cage(cage, grid);
  field.value = Eigen::VectorXcd::Zero(grid.size());
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < grid.size(); ++i)
    if (field.valid[i]) idx.push_back(i);
  Eigen::VectorXcd pts(static_cast<Eigen::Index>(idx.size()));
  for (size_t i = 0; i < idx.size(); ++i) pts[static_cast<Eigen::Index>(i)] = grid[idx[i]];
  const Eigen::VectorXcd v = values(pts);
  for (size_t i = 0; i < idx.size(); ++i) field.value[idx[i]] = v[static_cast<Eigen::Index>(i)];
  return field;
}

Eigen::VectorXcd read_points(const JsonValue& v, size_t min_count) {
  const auto e = v.elements();
  if (e.size() < min_count)
    v.fail("expected at least " + std::to_string(min_count) + " points [x, y], found " + std::to_string(e.size()));
  Eigen::VectorXcd z(static_cast<Eigen::Index>(e.size()));
  for (size_t i = 0; i < e.size(); ++i) {
    const auto xy = e[i].as_numbers(2);
    z[static_cast<Eigen::Index>(i)] = {xy[0], xy[1]};
  }
  return z;
}

}  // namespace deform
