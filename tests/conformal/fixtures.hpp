#pragma once
// Shared cages, points and oracles for the conformal tests.
#include <Eigen/Core>
#include <cmath>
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

/// Exact inverse of the Riemann map G of [-1,1]^2 with G(0) = 0, G'(0) > 0 (docs/DESIGN.md section 8):
/// G^{-1}(w) = e^{i pi/4} F(e^{-i pi/4} w) 2 sqrt(2) / varpi, F(w) = w 2F1(1/4, 1/2; 5/4; w^4), by its
/// power series (|w| <= 0.95, so w^4 <= 0.82 and 400 terms reach rounding); G(1) = 1 by the square's
/// symmetry.
inline cd square_inverse(cd w) {
  const cd rot = std::polar(1.0, kPi / 4);
  const cd x = w / rot, x4 = x * x * x * x;
  cd term = 1, sum = 1;
  for (int n = 0; n < 400; ++n) {
    term *= (0.25 + n) * (0.5 + n) / ((1.25 + n) * (n + 1.0)) * x4;
    sum += term;
  }
  const double varpi = 2.6220575542921198;
  return rot * x * sum * (2 * std::sqrt(2.0) / varpi);
}

}  // namespace deform::test
