#pragma once
// Union-find (disjoint sets) with path halving, each set's root its smallest element: the structure
// behind check_mesh's component and boundary-loop counts, its vertex links, and the vertex
// components of lib/skinning. Inline: the component passes call it per face corner on meshes of
// millions of faces.
#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace deform {

/// Disjoint sets over the elements 0..size()-1.
class UnionFind {
 public:
  /// @param n  elements 0..n-1, each its own set
  explicit UnionFind(size_t n = 0) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

  /// Adds element size() as a set of its own.
  ///
  /// @return  its index
  int add() {
    parent_.push_back(static_cast<int>(parent_.size()));
    return parent_.back();
  }

  /// Removes every element (size() becomes 0; the storage is kept for reuse).
  void clear() { parent_.clear(); }

  size_t size() const { return parent_.size(); }

  /// The root of x's set (its smallest element once unite is the only merge); halves the path.
  ///
  /// @param x  element in [0, size())
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }

  /// Merges the sets of a and b; the smaller root becomes the root of both.
  ///
  /// @param a, b  elements in [0, size())
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

}  // namespace deform
