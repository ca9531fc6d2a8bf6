#pragma once
// Shared test cages and point sets for the planar tests.
#include <Eigen/Core>
#include <cmath>
#include <algorithm>
#include <complex>
#include <vector>

#include "planar/cage.hpp"
#include "support/cage_points.hpp"

namespace deform::test {

using cd = std::complex<double>;

/// A concave 10-vertex polygon (a notched house with a reflex corner), counter-clockwise.
inline Eigen::VectorXcd concave_points() {
  Eigen::VectorXcd z(10);
  z << cd(0, 0), cd(4, 0), cd(4, 3), cd(3, 3), cd(3, 1.2), cd(2.2, 1.2), cd(2.2, 3.4), cd(1.6, 4.6),
      cd(0.3, 4.1), cd(0, 2.5);
  return z * 37.0 + Eigen::VectorXcd::Constant(10, cd(12, -5));  // pixel-like scale and offset
}

/// A giraffe-like polygon: body, long neck with a head, four legs; counter-clockwise, in pixels.
inline Eigen::VectorXcd giraffe_points() {
  const double p[][2] = {{100, 300}, {110, 300}, {112, 200}, {130, 200}, {132, 300}, {142, 300}, {145, 190},
                         {230, 190}, {233, 300}, {243, 300}, {246, 200}, {262, 200}, {265, 300}, {275, 300},
                         {272, 150}, {262, 130}, {255, 40},  {285, 25},  {290, 10},  {245, 15},  {238, 120},
                         {100, 140}};
  const int n = sizeof(p) / sizeof(p[0]);
  Eigen::VectorXcd z(n);
  for (int i = 0; i < n; ++i) z[i] = cd(p[i][0], -p[i][1] + 400);  // y up so the list is CCW
  return z;
}

/// Points strictly inside a cage: tests/support/cage_points.hpp (seed 7 by default).
using deform_test::points_inside;

/// Points on the cage: every vertex plus points on each open edge at t = 1e-7, 1e-3, 0.25, 0.5,
/// 0.8, 0.999, 1 - 1e-7 (close to the vertices too, where the limits are hardest).
inline Eigen::VectorXcd boundary_points(const Cage& cage) {
  const long n = cage.z.size();
  const double ts[] = {1e-7, 1e-3, 0.25, 0.5, 0.8, 0.999, 1 - 1e-7};
  std::vector<cd> out;
  for (long j = 0; j < n; ++j) {
    out.push_back(cage.z[j]);
    for (double t : ts) out.push_back((1 - t) * cage.z[j] + t * cage.z[(j + 1) % n]);
  }
  return Eigen::Map<Eigen::VectorXcd>(out.data(), static_cast<long>(out.size()));
}

}  // namespace deform::test
