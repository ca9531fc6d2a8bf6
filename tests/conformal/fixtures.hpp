#pragma once
// Shared cages, points and oracles for the conformal tests.
#include <Eigen/Core>
#include <complex>
#include <random>

#include "conformal/refined_cage.hpp"
#include "core/constants.hpp"
#include "planar/cage.hpp"

namespace deform::test {

using cd = std::complex<double>;
using deform::kPi;

/// The L-shape of Trefethen's lightning-solver test (docs/DESIGN.md section 8).
inline Cage l_shape() {
  Eigen::VectorXcd z(6);
  z << cd(2, 0), cd(2, 1), cd(1, 1), cd(1, 2), cd(0, 2), cd(0, 0);
  return make_cage(z, "L");
}

inline Cage square() {
  Eigen::VectorXcd z(4);
  z << cd(-1, -1), cd(1, -1), cd(1, 1), cd(-1, 1);
  return make_cage(z, "square");
}

/// A concave 7-gon with a reflex vertex.
inline Cage concave() {
  Eigen::VectorXcd z(7);
  z << cd(0, 0), cd(4, 0), cd(4, 3), cd(2.5, 1.5), cd(1.8, 3.4), cd(0.5, 3.6), cd(-0.4, 1.8);
  return make_cage(z, "concave");
}

/// Random points strictly inside the cage, at least `margin` from its boundary.
inline Eigen::VectorXcd inside_points(const Cage& cage, int count, double margin, unsigned seed = 3) {
  std::mt19937 rng(seed);
  const double x0 = cage.z.real().minCoeff(), x1 = cage.z.real().maxCoeff();
  const double y0 = cage.z.imag().minCoeff(), y1 = cage.z.imag().maxCoeff();
  std::uniform_real_distribution<double> X(x0, x1), Y(y0, y1);
  Eigen::VectorXcd out(count);
  const long n = cage.z.size();
  int got = 0;
  while (got < count) {
    const cd z(X(rng), Y(rng));
    Eigen::VectorXcd one(1);
    one[0] = z;
    if (!inside_cage(cage, one)[0]) continue;
    double d = 1e300;
    for (long j = 0; j < n; ++j) {
      const cd a = cage.z[j], b = cage.z[(j + 1) % n];
      const double t = std::clamp(std::real((z - a) / (b - a)), 0.0, 1.0);
      d = std::min(d, std::abs(z - (a + t * (b - a))));
    }
    if (d >= margin) out[got++] = z;
  }
  return out;
}

/// Coefficients sampling a function F at the basis nodes: CV at its vertex, CE at the mid-piece.
template <class F>
Eigen::VectorXcd nodal_values(const RefinedCage& rc, F&& f) {
  const long r = rc.z.size();
  Eigen::VectorXcd c(rc.functions);
  for (long j = 0; j < r; ++j) {
    c[rc.cv_minus[j]] = f(rc.z[j]);
    c[rc.cv_plus[j]] = f(rc.z[j]);
    c[rc.ce[j]] = f(0.5 * (rc.z[j] + rc.z[(j + 1) % r]));
  }
  return c;
}

}  // namespace deform::test
