#include "conformal/refined_cage.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace deform {

Eigen::VectorXi check_singular(const Cage& cage, const Eigen::VectorXi& singular) {
  const long n = cage.z.size();
  std::vector<int> s(singular.data(), singular.data() + singular.size());
  for (size_t i = 0; i < s.size(); ++i)
    if (s[i] < 0 || s[i] >= n) {
      std::ostringstream m;
      m << "singular vertex " << s[i] << " (entry " << i << ") is outside the cage's vertex range 0.." << n - 1;
      throw InternalError("check_singular", m.str());
    }
  std::sort(s.begin(), s.end());
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i] == s[i - 1]) {
      std::ostringstream m;
      m << "singular vertex " << s[i] << " is listed twice";
      throw InternalError("check_singular", m.str());
    }
  Eigen::VectorXi out(s.size());
  for (size_t i = 0; i < s.size(); ++i) out[i] = s[i];
  return out;
}

RefinedCage refine_cage(const Cage& cage, const Eigen::VectorXi& singular_in, RefineOptions::Mode mode, int pieces,
                        int levels, double ratio, const std::vector<int>& corners) {
  const long n = cage.z.size();
  const Eigen::VectorXi singular = check_singular(cage, singular_in);
  std::vector<char> is_sing(n, 0), corner(n, 0);
  for (long i = 0; i < singular.size(); ++i) is_sing[singular[i]] = 1;
  const bool graded = mode == RefineOptions::Mode::graded && levels > 0;
  if (corners.empty())
    for (long v = 0; v < n; ++v) corner[v] = is_sing[v] || std::abs(turning_angle(cage.z, v)) > 15.0 * kPi / 180;
  else
    for (int v : corners)
      if (v >= 0 && v < n) corner[v] = 1;
  if (!(ratio > 0 && ratio < 1)) ratio = 0.35;
  if (pieces <= 0) pieces = static_cast<int>(4 * n);

  double perimeter = 0;
  for (long e = 0; e < n; ++e) perimeter += std::abs(cage.z[(e + 1) % n] - cage.z[e]);
  const double h = perimeter / pieces;

  RefinedCage rc;
  rc.scale = cage_scale(cage);
  rc.singular = singular;
  std::vector<std::complex<double>> z;
  std::vector<int> original, edge;
  for (long e = 0; e < n; ++e) {
    const std::complex<double> a = cage.z[e], b = cage.z[(e + 1) % n];
    const double len = std::abs(b - a);
    const int count = std::max(1, static_cast<int>(std::lround(len / h)));
    // breakpoints as fractions of the edge, 0 included, 1 excluded (the next edge's start)
    std::vector<double> t;
    for (int i = 0; i < count; ++i) t.push_back(static_cast<double>(i) / count);
    if (graded) {
      const double first = 1.0 / count;  // the uniform piece touching each end, as a fraction
      double d = first;
      for (int l = 0; l < levels; ++l) {
        d *= ratio;
        // pieces far below the coincidence tolerance would merge with the corner (1e-9 of the cage)
        if (d * len < 1e-9 * rc.scale) break;
        if (corner[e]) t.push_back(d);
        if (corner[(e + 1) % n]) t.push_back(1 - d);
      }
    }
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end(), [](double x, double y) { return y - x < 1e-14; }), t.end());
    for (size_t i = 0; i < t.size(); ++i) {
      z.push_back(i == 0 ? a : a + t[i] * (b - a));
      original.push_back(i == 0 ? static_cast<int>(e) : -1);
      edge.push_back(static_cast<int>(e));
    }
  }
  const long r = static_cast<long>(z.size());
  rc.z = Eigen::Map<Eigen::VectorXcd>(z.data(), r);
  rc.original = Eigen::Map<Eigen::VectorXi>(original.data(), r);
  rc.edge = Eigen::Map<Eigen::VectorXi>(edge.data(), r);
  rc.cv_minus.resize(r);
  rc.cv_plus.resize(r);
  rc.ce.resize(r);
  rc.vertex_of.resize(singular.size());
  int col = 0, si = 0;
  for (long j = 0; j < r; ++j) {
    const bool sing = rc.original[j] >= 0 && is_sing[rc.original[j]];
    rc.cv_minus[j] = col++;
    rc.cv_plus[j] = sing ? col++ : rc.cv_minus[j];
    if (sing) rc.vertex_of[si++] = static_cast<int>(j);
    rc.ce[j] = col++;
  }
  rc.functions = col;
  return rc;
}

}  // namespace deform
