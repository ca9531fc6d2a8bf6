#include "skinning/poisson_pins.hpp"

#include "core/error.hpp"

namespace deform {

std::vector<int> poisson_fixed_vertices(const Eigen::VectorXi& component, const std::vector<int>& pins, PinMode mode) {
  if (mode == PinMode::kRootHandle) return pins;
  const int ncomp = component.size() ? component.maxCoeff() + 1 : 0;
  std::vector<int> fixed(ncomp, -1);
  for (int p : pins)
    if (fixed[component(p)] < 0) fixed[component(p)] = p;
  for (int c = 0; c < ncomp; ++c)
    if (fixed[c] < 0)
      throw InternalError("poisson_fixed_vertices", "component " + std::to_string(c) + " has no pin (the caller checks)");
  return fixed;
}

}  // namespace deform
