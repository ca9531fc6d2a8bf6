// Frames where smooth angle keys may overshoot (smooth_opening_extremes.hpp).
#include "planar_job/smooth_opening_extremes.hpp"

#include <array>
#include <cmath>

#include "core/key_interpolation.hpp"

namespace deform {

std::vector<double> smooth_opening_extremes(const PlanarKeyTimes& times, const std::vector<Eigen::VectorXd>& theta,
                                            Eigen::Index corners, size_t k) {
  const double fa = times.frames[k], fb = times.frames[k + 1];
  std::array<Eigen::VectorXd, 4> y;  // theta at s = 0, 1, 2, 3 (t = s / 3)
  for (int j = 0; j < 4; ++j) y[j] = interpolate_keyed(times.frames, theta, times.modes, fa + (fb - fa) * j / 3);
  std::vector<double> out;
  const auto add = [&](double s) {
    if (!(s > 0 && s < 3)) return;
    const double f = fa + (fb - fa) * s / 3;
    for (const double g : {std::floor(f), std::ceil(f)})
      if (g > fa && g < fb) out.push_back(g);
  };
  for (Eigen::Index i = 0; i < corners; ++i) {
    std::array<double, 4> d;
    for (int j = 0; j < 4; ++j) d[j] = y[j][2 * i + 1] - y[j][2 * i];
    // Newton form on s = 0..3: p'(s) = A s^2 + B s + C
    const double d1 = d[1] - d[0], d2 = d[2] - 2 * d[1] + d[0], d3 = d[3] - 3 * d[2] + 3 * d[1] - d[0];
    const double A = d3 / 2, B = d2 - d3, C = d1 - d2 / 2 + d3 / 3;
    if (std::abs(A) > 1e-12 * (std::abs(B) + std::abs(C))) {
      const double disc = B * B - 4 * A * C;
      if (disc < 0) continue;
      add((-B + std::sqrt(disc)) / (2 * A));
      add((-B - std::sqrt(disc)) / (2 * A));
    } else if (B != 0) {
      add(-C / B);
    }
  }
  return out;
}

}  // namespace deform
