#include "planar_job/planar_keys.hpp"

#include "core/error.hpp"

namespace deform {

CageKeys read_cage_keys(PlanarMethodFields& fields) {
  const PlanarJob& p = fields.job->planar;
  require_keys(fields, "a list of {\"frame\": F, \"cage\": [[x, y], ...]}");
  CageKeys k;
  k.times = fields.times;
  for (size_t i = 0; i < fields.keys.size(); ++i) {
    const JsonValue v = fields.keys[i].get("cage");
    k.given.push_back(read_points(v, 3));
    if (p.cage_obj.empty() && p.cage.size() > 0 && k.given.back().size() != p.cage.size())  // no cage: refused at /cage
      v.fail("has " + std::to_string(k.given.back().size()) + " vertices; the cage has " + std::to_string(p.cage.size()));
    k.paths.push_back(fields.keys[i].value().path());
  }
  return k;
}

void bind_cage_keys(CageKeys& keys, const Cage& cage, const std::string& job_file) {
  keys.target.clear();
  for (size_t i = 0; i < keys.given.size(); ++i) {
    if (keys.given[i].size() != cage.z.size())
      throw JobError(job_file, keys.paths[i] + "/cage", "has " + std::to_string(keys.given[i].size()) +
                                                            " vertices; the cage has " + std::to_string(cage.z.size()));
    keys.target.push_back(orient_like(cage, keys.given[i]));
  }
}

ControlKeys read_control_keys(PlanarMethodFields& fields) {
  require_keys(fields, "a list of {\"frame\": F, \"controls\": [[x, y], ...]}");
  ControlKeys k;
  k.controls = read_points(fields.top.get("controls"), 1);
  k.times = fields.times;
  for (JsonObject& ko : fields.keys) {
    const JsonValue v = ko.get("controls");
    k.target.push_back(read_points(v, 1));
    if (k.target.back().size() != k.controls.size())
      v.fail("has " + std::to_string(k.target.back().size()) + " targets; there are " +
             std::to_string(k.controls.size()) + " control points");
  }
  return k;
}

void check_controls_inside(const ControlKeys& keys, const Cage& cage, const std::string& job_file) {
  const auto inside = inside_cage(cage, keys.controls);
  for (Eigen::Index i = 0; i < inside.size(); ++i)
    if (!inside[i]) throw JobError(job_file, "/controls/" + std::to_string(i), "control point lies outside the cage");
}

}  // namespace deform
