#include "skinning/poisson_pins.hpp"

#include <map>

#include "core/error.hpp"
#include "skinning/mesh_components.hpp"

namespace deform {
namespace {

/// Per component: the bone it is pinned by (root where it holds a root-handle vertex), -1 if none.
std::vector<int> pinning_bone(const ComponentTable& parts, const Eigen::VectorXi& handles, int root, int& part_pinned) {
  std::vector<int> bone(static_cast<size_t>(parts.count()), -1);
  std::vector<std::map<int, int>> counts(static_cast<size_t>(parts.count()));
  for (int v = 0; v < handles.size(); ++v) {
    if (handles(v) < 0) continue;
    const auto c = static_cast<size_t>(parts.id(v));
    if (handles(v) == root) bone[c] = root;
    ++counts[c][handles(v)];
  }
  part_pinned = 0;
  for (size_t c = 0; c < bone.size(); ++c) {
    if (bone[c] >= 0) continue;
    int best = 0;
    for (const auto& [b, n] : counts[c])  // ascending bone index: ties keep the lowest
      if (n > best) best = n, bone[c] = b;
    if (bone[c] < 0)
      throw InternalError("stitch_pins", parts.describe(static_cast<int>(c)) + " has no handle vertex (the caller checks)");
    ++part_pinned;
  }
  return bone;
}

}  // namespace

StitchPins stitch_pins(const Eigen::MatrixXi& F, const Eigen::VectorXi& handles, int root, bool per_part) {
  StitchPins p;
  if (!per_part) {
    for (int v = 0; v < handles.size(); ++v)
      if (handles(v) == root) p.vertices.push_back(v);
    p.bones.assign(p.vertices.size(), root);
    return p;
  }
  const ComponentTable parts = component_table(F, static_cast<int>(handles.size()));
  const std::vector<int> bone = pinning_bone(parts, handles, root, p.part_pinned);
  for (int v = 0; v < handles.size(); ++v)
    if (handles(v) >= 0 && handles(v) == bone[static_cast<size_t>(parts.id(v))]) {
      p.vertices.push_back(v);
      p.bones.push_back(handles(v));
    }
  return p;
}

StitchPins all_handle_pins(const Eigen::VectorXi& handles) {
  StitchPins p;
  for (int v = 0; v < handles.size(); ++v)
    if (handles(v) >= 0) {
      p.vertices.push_back(v);
      p.bones.push_back(handles(v));
    }
  return p;
}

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
