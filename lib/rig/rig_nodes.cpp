#include "rig/rig_nodes.hpp"

#include "core/error.hpp"

namespace deform {

std::vector<Eigen::Affine3d> node_globals(const RigNodes& nodes, const std::vector<Eigen::Affine3d>& local) {
  const int n = nodes.size();
  if (static_cast<int>(local.size()) != n)
    throw InternalError("node_globals", std::to_string(local.size()) + " local transforms for " +
                                            std::to_string(n) + " nodes");
  std::vector<Eigen::Affine3d> g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int p = nodes.parent[static_cast<size_t>(i)];
    g[static_cast<size_t>(i)] = p < 0 ? local[static_cast<size_t>(i)] : g[static_cast<size_t>(p)] * local[static_cast<size_t>(i)];
  }
  return g;
}

int find_node(const RigNodes& nodes, const std::string& name) {
  for (int i = 0; i < nodes.size(); ++i)
    if (nodes.name[static_cast<size_t>(i)] == name) return i;
  return -1;
}

}  // namespace deform
