#pragma once
// Shared cages, points and oracles for the conformal tests.
#include <Eigen/Core>
#include <complex>

#include "conformal/refined_cage.hpp"
#include "core/constants.hpp"
#include "planar/cage.hpp"
#include "support/cage_points.hpp"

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

/// Points strictly inside a cage: tests/support/cage_points.hpp (the conformal tests use seed 3).
using deform_test::points_inside;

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
