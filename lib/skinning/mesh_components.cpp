#include "skinning/mesh_components.hpp"

#include <vector>

#include "mesh/union_find.hpp"

namespace deform {

Eigen::VectorXi vertex_components(const Eigen::MatrixXi& F, int vertices) {
  // Path halving (UnionFind): linear enough for meshes of millions of faces.
  UnionFind sets(vertices);
  for (long f = 0; f < F.rows(); ++f)
    for (int c = 1; c < 3; ++c) sets.unite(F(f, 0), F(f, c));  // root = smallest vertex
  Eigen::VectorXi comp(vertices);
  std::vector<int> id(vertices, -1);
  int n = 0;
  for (int v = 0; v < vertices; ++v) {
    const int r = sets.find(v);
    if (id[r] < 0) id[r] = n++;
    comp(v) = id[r];
  }
  return comp;
}

std::string ComponentTable::describe(int c) const {
  return "connected component " + std::to_string(c) + " of the mesh (" + std::to_string(size[c]) +
         " vertices, first vertex " + std::to_string(first[c]) + ")";
}

ComponentTable component_table(const Eigen::MatrixXi& F, int vertices) {
  ComponentTable t;
  t.id = vertex_components(F, vertices);
  const int ncomp = t.id.size() ? t.id.maxCoeff() + 1 : 0;
  t.first.assign(ncomp, -1);
  t.size.assign(ncomp, 0);
  for (int v = 0; v < vertices; ++v) {
    if (t.first[t.id(v)] < 0) t.first[t.id(v)] = v;
    ++t.size[t.id(v)];
  }
  return t;
}

}  // namespace deform
