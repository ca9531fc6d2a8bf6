#include "skinning/mesh_components.hpp"

#include <numeric>
#include <vector>

namespace deform {

Eigen::VectorXi vertex_components(const Eigen::MatrixXi& F, int vertices) {
  // Union-find with path halving; linear enough for meshes of millions of faces.
  std::vector<int> parent(vertices);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (long f = 0; f < F.rows(); ++f)
    for (int c = 1; c < 3; ++c) {
      int a = find(F(f, 0)), b = find(F(f, c));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);  // root = smallest vertex
    }
  Eigen::VectorXi comp(vertices);
  std::vector<int> id(vertices, -1);
  int n = 0;
  for (int v = 0; v < vertices; ++v) {
    const int r = find(v);
    if (id[r] < 0) id[r] = n++;
    comp(v) = id[r];
  }
  return comp;
}

}  // namespace deform
