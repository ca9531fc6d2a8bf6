#pragma once
// Random points inside a cage, for the tests of the planar and conformal modules (and any test
// linking them: it needs planar/cage.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <complex>
#include <random>
#include <vector>

#include "planar/cage.hpp"

namespace deform_test {

/// Points strictly inside `cage`, rejection-sampled from its bounding box with a std::mt19937 of
/// `seed` (the same points on every run of one build), each farther than `margin` from the boundary.
///
/// @param cage    n-vertex cage
/// @param count   points wanted
/// @param margin  smallest distance to the boundary, in the cage's units
/// @param seed    seed of the stream
/// @return        count points
inline Eigen::VectorXcd points_inside(const deform::Cage& cage, int count, double margin = 0, unsigned seed = 7) {
  using cd = std::complex<double>;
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
    if (!deform::inside_cage(cage, one)[0]) continue;
    double dmin = 1e300;
    for (long j = 0; j < n; ++j) {
      const cd a = cage.z[j], b = cage.z[(j + 1) % n], d = b - a;
      const double t = std::clamp(((p - a) * std::conj(d)).real() / std::norm(d), 0.0, 1.0);
      dmin = std::min(dmin, std::abs(p - (a + t * d)));
    }
    if (dmin > margin) out.push_back(p);
  }
  return Eigen::Map<Eigen::VectorXcd>(out.data(), count);
}

}  // namespace deform_test
