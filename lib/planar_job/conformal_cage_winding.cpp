#include "planar_job/conformal_cage_winding.hpp"

#include <cmath>
#include <cstdio>

#include "conformal/angle_prescription.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"

namespace deform {

std::vector<double> read_edge_angles(JsonObject& key) {
  std::vector<double> a;
  if (auto v = key.find("edge_angles")) {
    for (const JsonValue& e : v->elements()) {
      a.push_back(e.as_number());
      // 10,000 turns: far beyond any animation, and the turns stay exact integers in a double
      if (std::abs(a.back()) > 3.6e6) e.fail("expected an angle within +-3.6e6 degrees (10,000 turns)");
    }
    if (a.empty()) v->fail("expected one angle (degrees) per cage edge");
  }
  return a;
}

long edge_angle_turns(const Cage& cage, const Eigen::VectorXcd& target, const std::vector<double>& degrees,
                      const std::string& file, const std::string& path) {
  const long n = cage.z.size();
  if (static_cast<long>(degrees.size()) != n)
    throw JobError(file, path, "has " + std::to_string(degrees.size()) + " angles; the cage has " + std::to_string(n) + " edges");
  const Eigen::VectorXd rot = target_edge_rotations(cage, target);
  long first = 0;
  for (long e = 0; e < n; ++e) {  // e in the job's edge order
    // the job's edge e runs input vertices e -> e+1; reversed (a clockwise input), it is cage edge n - 2 - e
    const long ce = cage.was_clockwise ? (2 * n - 2 - e) % n : e;
    const double given = degrees[static_cast<size_t>(e)] * kPi / 180;
    const long k = std::lround((given - rot[ce]) / (2 * kPi));
    const double off = (given - rot[ce] - 2 * kPi * static_cast<double>(k)) * 180 / kPi;
    char m[300];
    if (std::abs(off) > kEdgeAngleToleranceDegrees) {
      std::snprintf(m, sizeof m,
                    "edge %ld turns by %.6g degrees, but the key's cage turns it by %.6g degrees (modulo 360): "
                    "the winding disagrees with the cage by %.3g degrees",
                    e, degrees[static_cast<size_t>(e)], std::remainder(rot[ce] * 180 / kPi, 360.0), off);
      throw JobError(file, path + "/" + std::to_string(e), m);
    }
    if (e == 0) first = k;
    if (k != first) {
      std::snprintf(m, sizeof m,
                    "edge %ld winds %ld full turns beyond the cage's own rotation, edge 0 winds %ld: the corners "
                    "between them would turn by full turns (no conformal map); give every edge the same turns",
                    e, k, first);
      throw JobError(file, path + "/" + std::to_string(e), m);
    }
  }
  return first;
}

}  // namespace deform
