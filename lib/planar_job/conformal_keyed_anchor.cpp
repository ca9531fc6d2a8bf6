#include "planar_job/conformal_keyed_anchor.hpp"

#include <cmath>

#include "core/key_interpolation.hpp"

namespace deform {
namespace {

double read_scale(const JsonObject& o) {
  const double s = o.get_number("scale", 1.0);
  if (!(s > 0)) o.get("scale").fail("expected a scale > 0 (|f'| at the anchor point)");
  return s;
}

}  // namespace

ConformalAnchor read_conformal_anchor(PlanarMethodFields& fields) {
  ConformalAnchor a;
  if (auto av = fields.top.find("anchor")) {
    JsonObject ao(*av);
    const auto p = ao.get("point").as_numbers(2);
    a.point = std::complex<double>(p[0], p[1]);
    a.target = *a.point;
    if (auto t = ao.find("target")) {
      const auto q = t->as_numbers(2);
      a.target = {q[0], q[1]};
    }
    a.scale = read_scale(ao);
    ao.finish();
  }
  bool any = false;
  for (JsonObject& ko : fields.keys) any = any || ko.has("anchor");
  if (!any) return a;
  for (JsonObject& ko : fields.keys) {
    Eigen::Vector3d v(a.target.real(), a.target.imag(), std::log(a.scale));
    if (auto kv = ko.find("anchor")) {
      if (!a.point) kv->fail("a keyed anchor needs the job's \"anchor\" with its \"point\"");
      JsonObject ko_anchor(*kv);
      if (auto pv = ko_anchor.find("point"))
        pv->fail("the anchor point cannot be keyed (the precompute evaluates the coordinates there): give it in the job's \"anchor\"");
      if (auto t = ko_anchor.find("target")) {
        const auto q = t->as_numbers(2);
        v[0] = q[0];
        v[1] = q[1];
      }
      if (ko_anchor.has("scale")) v[2] = std::log(read_scale(ko_anchor));
      ko_anchor.finish();
    }
    a.keyed.push_back(v);
  }
  return a;
}

void conformal_anchor_at(const ConformalAnchor& a, const PlanarKeyTimes& times, double frame,
                         std::complex<double>& target, double& scale) {
  if (a.keyed.empty()) {
    target = a.target;
    scale = a.scale;
    return;
  }
  const Eigen::Vector3d v = interpolate_keyed(times.frames, a.keyed, times.modes, frame);
  target = {v[0], v[1]};
  scale = std::exp(v[2]);
}

}  // namespace deform
