#include <catch2/catch.hpp>
#include <queue>
#include <random>

#include "mesh/union_find.hpp"

using namespace deform;

TEST_CASE("union-find: each set's root is its smallest element") {
  UnionFind u(7);
  u.unite(5, 3);
  u.unite(3, 1);
  u.unite(6, 4);
  CHECK(u.find(5) == 1);
  CHECK(u.find(3) == 1);
  CHECK(u.find(1) == 1);
  CHECK(u.find(6) == 4);
  CHECK(u.find(0) == 0);
  CHECK(u.find(2) == 2);
  u.unite(4, 5);  // merges {1, 3, 5} and {4, 6}
  CHECK(u.find(6) == 1);
  CHECK(u.add() == 7);
  CHECK(u.size() == 8);
  CHECK(u.find(7) == 7);
  u.clear();
  CHECK(u.size() == 0);
  CHECK(u.add() == 0);
}

TEST_CASE("union-find agrees with a breadth-first labelling of random graphs") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 60), m = static_cast<int>(rng() % 80);
    std::vector<std::vector<int>> adj(n);
    UnionFind u(n);
    for (int e = 0; e < m; ++e) {
      const int a = static_cast<int>(rng() % n), b = static_cast<int>(rng() % n);
      adj[a].push_back(b);
      adj[b].push_back(a);
      u.unite(a, b);
    }
    // BFS from the smallest unlabelled vertex: its label is the component's smallest element.
    std::vector<int> label(n, -1);
    for (int s = 0; s < n; ++s) {
      if (label[s] >= 0) continue;
      std::queue<int> q;
      q.push(s);
      label[s] = s;
      while (!q.empty()) {
        const int v = q.front();
        q.pop();
        for (int w : adj[v])
          if (label[w] < 0) label[w] = s, q.push(w);
      }
    }
    for (int v = 0; v < n; ++v) CHECK(u.find(v) == label[v]);
  }
}
