// The three MLS variants (Schaefer, McPhail, Warren 2006) against the weighted least-squares problem
// each solves, set up and solved generically in tests/support/mls_oracle.hpp (QR for affine and
// similarity, a search over the angle for rigid), on random points for several seeds, plus the
// reproduction properties of each class and interpolation of the controls.
#include <catch2/catch.hpp>

#include <functional>
#include <random>

#include "core/error.hpp"
#include "planar/grid_mesh.hpp"
#include "planar/mls.hpp"
#include "planar/mls_variants.hpp"
#include "support/mls_oracle.hpp"

using namespace deform;
using cd = std::complex<double>;

namespace {

struct Points {
  Eigen::VectorXcd p, q, v;
};

/// p controls in [0, 400]^2, targets moved by up to 40 px, 200 points in [-40, 440]^2 (outside the
/// controls' hull too, where MLS extrapolates).
Points random_points(int controls, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 400), d(-40, 40);
  Points s;
  s.p.resize(controls);
  s.q.resize(controls);
  for (int i = 0; i < controls; ++i) {
    s.p[i] = cd(u(rng), u(rng));
    s.q[i] = s.p[i] + cd(d(rng), d(rng));
  }
  s.v.resize(200);
  for (int i = 0; i < 200; ++i) s.v[i] = cd(u(rng) * 1.2 - 40, u(rng) * 1.2 - 40);
  return s;
}

double max_abs(const Eigen::VectorXcd& v) { return v.cwiseAbs().maxCoeff(); }

const MlsVariant kVariants[] = {MlsVariant::kAffine, MlsVariant::kSimilarity, MlsVariant::kRigid};

}  // namespace

TEST_CASE("each MLS variant equals its weighted least-squares fit solved generically, on random points") {
  for (MlsVariant variant : kVariants)
    for (unsigned seed : {1u, 7u, 23u, 99u})
      for (double alpha : {1.0, 1.7}) {
        const Points s = random_points(5 + int(seed % 11), seed);
        const Eigen::VectorXcd f = mls_variant_warp(variant, s.p, s.q, s.v, alpha);
        REQUIRE(f.allFinite());
        // The rigid oracle finds its angle by a search: |df/dt| ~ |v - p*| ~ 500 px times ~1e-8 rad
        double worst = 0;
        for (Eigen::Index i = 0; i < s.v.size(); ++i)
          worst = std::max(worst, std::abs(f[i] - deform_test::mls_oracle(mls_variant_name(variant), s.p, s.q, s.v[i], alpha)));
        INFO(mls_variant_name(variant) << " seed " << seed << " alpha " << alpha);
        CHECK(worst < (variant == MlsVariant::kRigid ? 1e-5 : 1e-8));
      }
}

TEST_CASE("the MLS variants differ from each other (the comparison above can fail)") {
  const Points s = random_points(9, 3);
  const Eigen::VectorXcd a = mls_variant_warp(MlsVariant::kAffine, s.p, s.q, s.v);
  const Eigen::VectorXcd sim = mls_variant_warp(MlsVariant::kSimilarity, s.p, s.q, s.v);
  const Eigen::VectorXcd r = mls_variant_warp(MlsVariant::kRigid, s.p, s.q, s.v);
  CHECK(max_abs(a - sim) > 0.1);
  CHECK(max_abs(sim - r) > 0.1);
  CHECK(max_abs(a - r) > 0.1);
  // similarity through the variant dispatch is the existing direct warp, bit for bit
  CHECK(max_abs(sim - mls_warp(s.p, s.q, s.v)) == 0);
}

TEST_CASE("each MLS variant reproduces a map of its class exactly and interpolates the controls") {
  for (unsigned seed : {2u, 5u, 11u}) {
    const Points s = random_points(8, seed);
    // affine: any linear part (here with shear and reflection) plus translation
    const double m00 = 1.3, m10 = -0.4, m01 = 0.25, m11 = -0.8;
    auto affine = [&](cd x) { return cd(x.real() * m00 + x.imag() * m10 + 17, x.real() * m01 + x.imag() * m11 - 9); };
    const cd sim_a = 0.6 * std::polar(1.0, 2.2), t(-31, 44);
    auto similarity = [&](cd x) { return sim_a * x + t; };
    auto rigid = [&](cd x) { return std::polar(1.0, -0.9) * x + t; };
    struct Case {
      MlsVariant variant;
      std::function<cd(cd)> map;
    };
    for (const Case& c : {Case{MlsVariant::kAffine, affine}, Case{MlsVariant::kSimilarity, similarity},
                          Case{MlsVariant::kRigid, rigid}}) {
      INFO(mls_variant_name(c.variant) << " seed " << seed);
      Eigen::VectorXcd q(s.p.size()), expect(s.v.size());
      for (Eigen::Index i = 0; i < s.p.size(); ++i) q[i] = c.map(s.p[i]);
      for (Eigen::Index i = 0; i < s.v.size(); ++i) expect[i] = c.map(s.v[i]);
      for (double alpha : {1.0, 2.5}) CHECK(max_abs(mls_variant_warp(c.variant, s.p, q, s.v, alpha) - expect) < 1e-9 * max_abs(expect));
      // interpolation: f(p_i) = q_i for any targets (random ones here)
      CHECK(max_abs(mls_variant_warp(c.variant, s.p, s.q, s.p) - s.q) < 1e-10 * max_abs(s.q));
    }
  }
}

TEST_CASE("affine MLS coordinates are real, sum to 1 and reproduce their point") {
  const Points s = random_points(10, 4);
  const Eigen::MatrixXcd M = mls_affine_coordinates(s.p, s.v, 1.3);
  CHECK(M.imag().cwiseAbs().maxCoeff() == 0);
  CHECK(max_abs(M.rowwise().sum() - Eigen::VectorXcd::Ones(s.v.size())) < 1e-12);
  CHECK(max_abs(M * s.p - s.v) < 1e-10 * max_abs(s.v));
  CHECK((mls_affine_coordinates(s.p, s.p) - Eigen::MatrixXcd::Identity(10, 10)).cwiseAbs().maxCoeff() == 0);
}

TEST_CASE("rigid MLS with equal targets takes the identity rotation, and a huge alpha stays finite") {
  // All targets equal: N = 0 and the rotation is undefined; the identity is taken, never NaN. With
  // alpha = 1e6 the weights leave the nearest control only (p* = p_k): f(v) = q + (v - p_k) there.
  const Points s = random_points(6, 8);
  const Eigen::VectorXcd same = Eigen::VectorXcd::Constant(6, cd(100, 100));
  const Eigen::VectorXcd f = mls_rigid_warp(s.p, same, s.v, 1e6);
  REQUIRE(f.allFinite());
  for (Eigen::Index i = 0; i < s.v.size(); ++i) {
    Eigen::Index k = 0;
    (s.p.array() - s.v[i]).abs().minCoeff(&k);
    CHECK(std::abs(f[i] - (same[k] + s.v[i] - s.p[k])) < 1e-9 * 500);
  }
  CHECK(max_abs(mls_rigid_warp(s.p, same, s.p) - same) < 1e-10);
  CHECK(mls_rigid_warp(s.p, s.q, s.v, 1e6).allFinite());
  CHECK(mls_affine_coordinates(s.p, s.v, 1e6).allFinite());
}

TEST_CASE("MLS variants refuse bad controls as internal errors (the job names the field first)") {
  Eigen::VectorXcd one(2);
  one << cd(1, 1), cd(1, 1);
  Eigen::VectorXcd v(1);
  v << cd(0, 0);
  CHECK_THROWS_AS(mls_rigid_warp(one, one, v), InternalError);
  CHECK_THROWS_AS(mls_affine_coordinates(one, v), InternalError);
  MlsVariant parsed = MlsVariant::kSimilarity;
  CHECK(parse_mls_variant("rigid", parsed));
  CHECK(parsed == MlsVariant::kRigid);
  CHECK_FALSE(parse_mls_variant("Rigid", parsed));
  CHECK_FALSE(parse_mls_variant("projective", parsed));
}

TEST_CASE("grid_mesh covers the rectangle with positive triangles, its last row and column on the edge") {
  for (double spacing : {10.0, 7.0, 64.0}) {
    const PlanarMesh m = grid_mesh(50, 30, spacing);
    INFO("spacing " << spacing);
    CHECK(double(m.z.size()) == grid_mesh_points(50, 30, spacing));
    CHECK(m.z.real().maxCoeff() == 50);
    CHECK(m.z.imag().maxCoeff() == 30);
    CHECK(m.z.real().minCoeff() == 0);
    double area = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const cd a = m.z[m.F(f, 0)], b = m.z[m.F(f, 1)], c = m.z[m.F(f, 2)];
      const double twice = std::imag(std::conj(b - a) * (c - a));
      CHECK(twice > 0);
      area += twice / 2;
    }
    CHECK(area == Approx(50.0 * 30.0).epsilon(1e-12));
  }
  CHECK_THROWS_AS(grid_mesh(50, 30, 0), InternalError);
  CHECK_THROWS_AS(grid_mesh(1e9, 1e9, 1), InternalError);
}
