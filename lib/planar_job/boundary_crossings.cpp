// Self-crossings of a mapped boundary (boundary_crossings.hpp).
#include "planar_job/boundary_crossings.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <utility>
#include <vector>

namespace deform {
namespace {

/// The edges used by exactly one triangle, as (smaller, larger) vertex pairs in a fixed order.
std::vector<std::array<int, 2>> boundary_edges(const Eigen::MatrixXi& F) {
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::array<int, 2>> out;
  for (const auto& [e, n] : uses)
    if (n == 1) out.push_back({e.first, e.second});
  return out;
}

double orient(const Eigen::MatrixXd& p, int a, int b, int c) {
  return (p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(b, 1) - p(a, 1)) * (p(c, 0) - p(a, 0));
}

}  // namespace

long boundary_crossings(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F) {
  const std::vector<std::array<int, 2>> edges = boundary_edges(F);
  // Sweep in x: edges sorted by their left end; an edge meets only those starting before its right end.
  struct Span {
    double lo, hi;
    int e;
  };
  std::vector<Span> spans;
  spans.reserve(edges.size());
  for (size_t i = 0; i < edges.size(); ++i) {
    const double x0 = xy(edges[i][0], 0), x1 = xy(edges[i][1], 0);
    spans.push_back({std::min(x0, x1), std::max(x0, x1), static_cast<int>(i)});
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.lo < b.lo || (a.lo == b.lo && a.e < b.e); });
  long crossings = 0;
  for (size_t i = 0; i < spans.size(); ++i) {
    const auto& e = edges[static_cast<size_t>(spans[i].e)];
    for (size_t j = i + 1; j < spans.size() && spans[j].lo <= spans[i].hi; ++j) {
      const auto& g = edges[static_cast<size_t>(spans[j].e)];
      if (e[0] == g[0] || e[0] == g[1] || e[1] == g[0] || e[1] == g[1]) continue;
      const double o1 = orient(xy, e[0], e[1], g[0]), o2 = orient(xy, e[0], e[1], g[1]);
      if (!(o1 * o2 < 0)) continue;
      const double o3 = orient(xy, g[0], g[1], e[0]), o4 = orient(xy, g[0], g[1], e[1]);
      if (o3 * o4 < 0) ++crossings;
    }
  }
  return crossings;
}

}  // namespace deform
