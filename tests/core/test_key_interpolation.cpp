// Keyframe interpolation modes (core/key_interpolation.hpp).
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "core/key_interpolation.hpp"

using namespace deform;

namespace {
double eval(const std::vector<double>& f, const std::vector<double>& v, const std::vector<KeyInterpolation>& m, double x) {
  std::vector<Eigen::VectorXd> vv;
  for (double a : v) vv.push_back(Eigen::VectorXd::Constant(1, a));
  return interpolate_keyed(f, vv, m, x)(0);
}
}  // namespace

TEST_CASE("linear keys blend as (1 - t) a + t b, held outside the keys", "[keys]") {
  const std::vector<double> f{1, 5, 11};
  const std::vector<double> v{2, -3, 7};
  CHECK(eval(f, v, {}, 0) == 2);
  CHECK(eval(f, v, {}, 20) == 7);
  const double t = (3.0 - 1) / (5 - 1);
  CHECK(eval(f, v, {}, 3) == (1 - t) * 2 + t * -3);  // bit-identical to the formula before modes
}

TEST_CASE("step keys hold the earlier key until the next frame", "[keys]") {
  const std::vector<double> f{1, 5, 11};
  const std::vector<double> v{2, -3, 7};
  const std::vector<KeyInterpolation> m(3, KeyInterpolation::kStep);
  CHECK(eval(f, v, m, 4.999) == 2);
  CHECK(eval(f, v, m, 5) == -3);
  CHECK(eval(f, v, m, 10) == -3);
}

TEST_CASE("smooth keys interpolate the keys, reproduce linear data, and are C1", "[keys]") {
  const std::vector<double> f{0, 2, 3, 7, 8};
  const std::vector<KeyInterpolation> m(5, KeyInterpolation::kSmooth);
  // Data on a line: Catmull-Rom tangents are its slope, so the Hermite cubic is the line itself.
  std::vector<double> line;
  for (double x : f) line.push_back(3 * x - 1);
  for (double x = 0; x <= 8; x += 0.37) CHECK(eval(f, line, m, x) == Approx(3 * x - 1).margin(1e-12));
  const std::vector<double> v{0, 4, -1, 2, 5};
  for (size_t i = 0; i < f.size(); ++i) CHECK(eval(f, v, m, f[i]) == Approx(v[i]).margin(1e-14));
  // C1 at the inner keys: one-sided finite differences agree with the Catmull-Rom tangent.
  for (size_t i = 1; i + 1 < f.size(); ++i) {
    const double h = 1e-6, x = f[i];
    const double left = (eval(f, v, m, x) - eval(f, v, m, x - h)) / h;
    const double right = (eval(f, v, m, x + h) - eval(f, v, m, x)) / h;
    const double tangent = (v[i + 1] - v[i - 1]) / (f[i + 1] - f[i - 1]);
    CHECK(left == Approx(tangent).margin(1e-4));
    CHECK(right == Approx(tangent).margin(1e-4));
  }
}

TEST_CASE("a segment takes the mode of the key it leaves", "[keys]") {
  const std::vector<double> f{0, 10, 20};
  const std::vector<double> v{0, 10, 0};
  const std::vector<KeyInterpolation> m{KeyInterpolation::kStep, KeyInterpolation::kLinear, KeyInterpolation::kStep};
  CHECK(eval(f, v, m, 5) == 0);
  CHECK(eval(f, v, m, 15) == Approx(5));
}

TEST_CASE("mode names and broken contracts", "[keys]") {
  KeyInterpolation k;
  CHECK(parse_key_interpolation("smooth", k));
  CHECK(k == KeyInterpolation::kSmooth);
  CHECK_FALSE(parse_key_interpolation("cubic", k));
  CHECK_THROWS_AS(key_stencil({}, {}, 0), InternalError);
  CHECK_THROWS_AS(key_stencil({1, 1}, {}, 1), InternalError);
  CHECK_THROWS_AS(key_stencil({1, 2}, {KeyInterpolation::kStep}, 1), InternalError);
}
