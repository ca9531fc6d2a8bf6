// Self-crossings of a mapped boundary (boundary_crossings.hpp).
#include "planar_job/boundary_crossings.hpp"

#include <algorithm>
#include <utility>
#include <vector>

namespace deform {
namespace {

double orient(const Eigen::MatrixXd& p, int a, int b, int c) {
  return (p(b, 0) - p(a, 0)) * (p(c, 1) - p(a, 1)) - (p(b, 1) - p(a, 1)) * (p(c, 0) - p(a, 0));
}

}  // namespace

Eigen::MatrixXi boundary_edges(const Eigen::MatrixXi& F) {
  // Every triangle's three edges as (smaller, larger) pairs, sorted: an edge listed once is boundary.
  std::vector<std::pair<int, int>> all;
  all.reserve(static_cast<size_t>(3 * F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      all.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(all.begin(), all.end());
  std::vector<std::pair<int, int>> once;
  for (size_t i = 0; i < all.size();) {
    size_t j = i + 1;
    while (j < all.size() && all[j] == all[i]) ++j;
    if (j - i == 1) once.push_back(all[i]);
    i = j;
  }
  Eigen::MatrixXi out(static_cast<Eigen::Index>(once.size()), 2);
  for (size_t i = 0; i < once.size(); ++i) out.row(static_cast<Eigen::Index>(i)) << once[i].first, once[i].second;
  return out;
}

long boundary_crossings(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& edges) {
  // Sweep in x: edges sorted by their left end; an edge meets only those starting before its right end.
  struct Span {
    double lo, hi;
    int e;
  };
  std::vector<Span> spans;
  spans.reserve(static_cast<size_t>(edges.rows()));
  for (Eigen::Index i = 0; i < edges.rows(); ++i) {
    const double x0 = xy(edges(i, 0), 0), x1 = xy(edges(i, 1), 0);
    spans.push_back({std::min(x0, x1), std::max(x0, x1), static_cast<int>(i)});
  }
  std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.lo < b.lo || (a.lo == b.lo && a.e < b.e); });
  long crossings = 0;
  for (size_t i = 0; i < spans.size(); ++i) {
    const Eigen::Vector2i e = edges.row(spans[i].e).transpose();
    for (size_t j = i + 1; j < spans.size() && spans[j].lo <= spans[i].hi; ++j) {
      const Eigen::Vector2i g = edges.row(spans[j].e).transpose();
      if (e[0] == g[0] || e[0] == g[1] || e[1] == g[0] || e[1] == g[1]) continue;
      const double o1 = orient(xy, e[0], e[1], g[0]), o2 = orient(xy, e[0], e[1], g[1]);
      if (!(o1 * o2 < 0)) continue;
      const double o3 = orient(xy, g[0], g[1], e[0]), o4 = orient(xy, g[0], g[1], e[1]);
      if (o3 * o4 < 0) ++crossings;
    }
  }
  return crossings;
}

bool image_overlaps(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F, long crossings) {
  if (crossings > 0) return true;
  Eigen::VectorXd area(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) area[f] = orient(xy, F(f, 0), F(f, 1), F(f, 2));
  if (area.size() == 0) return false;
  const double tiny = 1e-12 * area.cwiseAbs().maxCoeff();
  bool positive = false, negative = false;
  for (Eigen::Index f = 0; f < area.size(); ++f) {
    positive = positive || area[f] > tiny;
    negative = negative || area[f] < -tiny;
  }
  return positive && negative;
}

}  // namespace deform
