#pragma once
// Shared test cages and point sets for the planar tests.
#include <Eigen/Core>
#include <cmath>
#include <algorithm>
#include <complex>
#include <random>
#include <vector>

#include "planar/cage.hpp"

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

/// Points strictly inside `cage`, rejection-sampled from its bounding box (deterministic seed),
/// kept at least `margin` away from the boundary.
inline Eigen::VectorXcd interior_points(const Cage& cage, int count, double margin = 0, unsigned seed = 7) {
  std::mt19937 rng(seed);
  const double x0 = cage.z.real().minCoeff(), x1 = cage.z.real().maxCoeff();
  const double y0 = cage.z.imag().minCoeff(), y1 = cage.z.imag().maxCoeff();
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  std::vector<cd> out;
  const long n = cage.z.size();
  while (static_cast<int>(out.size()) < count) {
    const cd p(ux(rng), uy(rng));
    Eigen::VectorXcd one(1);
    one[0] = p;
    if (!inside_cage(cage, one)[0]) continue;
    double dmin = 1e300;
    for (long j = 0; j < n; ++j) {
      const cd a = cage.z[j], b = cage.z[(j + 1) % n], d = b - a;
      double t = std::clamp(((p - a) * std::conj(d)).real() / std::norm(d), 0.0, 1.0);
      dmin = std::min(dmin, std::abs(p - (a + t * d)));
    }
    if (dmin > margin) out.push_back(p);
  }
  return Eigen::Map<Eigen::VectorXcd>(out.data(), count);
}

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
