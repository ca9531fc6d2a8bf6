#include "planar_job/p2p_derivative_handles.hpp"

#include <cmath>
#include <set>
#include <string>

#include "core/constants.hpp"
#include "core/key_interpolation.hpp"

namespace deform {

P2PDerivativeHandles read_p2p_derivative_handles(PlanarMethodFields& fields, int p) {
  P2PDerivativeHandles h;
  if (auto d = fields.top.find("derivatives")) {
    JsonObject dobj(*d);
    std::set<int> seen;
    const JsonValue cv = dobj.get("controls");
    for (const JsonValue& e : cv.elements()) {
      const int i = e.as_int();
      if (i < 0 || i >= p)
        e.fail("control " + std::to_string(i) + " is out of range: there are " + std::to_string(p) +
               " control points (0.." + std::to_string(p - 1) + ")");
      if (!seen.insert(i).second) e.fail("control " + std::to_string(i) + " is listed twice");
      h.controls.push_back(i);
    }
    if (h.controls.empty()) cv.fail("expected at least one control index");
    h.weight = dobj.get_number("weight", 1.0);
    if (!(h.weight > 0)) dobj.get("weight").fail("expected a weight > 0");
    dobj.finish();
  }
  const size_t m = h.controls.size();
  for (JsonObject& ko : fields.keys) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(2 * m));  // scale 1, rotate 0
    if (auto kd = ko.find("derivatives")) {
      if (m == 0) kd->fail("derivative handles need \"derivatives\": {\"controls\": [...]} on the job");
      const std::vector<JsonValue> es = kd->elements();
      if (es.size() != m)
        kd->fail("has " + std::to_string(es.size()) + " entries; \"derivatives\"/\"controls\" names " +
                 std::to_string(m) + " controls");
      for (size_t j = 0; j < m; ++j) {
        JsonObject eo(es[j]);
        const double rotate = eo.get_number("rotate", 0.0);
        double scale = 1;
        if (auto sv = eo.find("scale")) {
          if (!sv->raw().is_number()) sv->fail("expected a number (a scale > 0)");
          scale = sv->raw().get<double>();
          if (!std::isfinite(scale) || !(scale > 0))
            sv->fail("expected a finite scale > 0 (|g'| at the control; 0 would make the map vanish there)");
        }
        eo.finish();
        v[static_cast<Eigen::Index>(j)] = std::log(scale);
        v[static_cast<Eigen::Index>(m + j)] = rotate * kPi / 180;
      }
    }
    h.keyed.push_back(v);
  }
  return h;
}

Eigen::VectorXcd p2p_derivatives_at(const P2PDerivativeHandles& h, const PlanarKeyTimes& times, double frame) {
  const Eigen::Index m = static_cast<Eigen::Index>(h.controls.size());
  Eigen::VectorXcd d(m);
  if (m == 0) return d;
  const Eigen::VectorXd v = interpolate_keyed(times.frames, h.keyed, times.modes, frame);
  for (Eigen::Index j = 0; j < m; ++j) d[j] = std::exp(std::complex<double>(v[j], v[m + j]));
  return d;
}

void hash_p2p_derivative_handles(const P2PDerivativeHandles& h, ContentHash& key) {
  if (h.controls.empty()) return;
  key.add(std::string_view("derivatives"));
  key.add(h.controls.data(), sizeof(int) * h.controls.size());
  key.add(h.weight);
}

}  // namespace deform
