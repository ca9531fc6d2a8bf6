// The Poisson stitcher's two factorization backends (issue 10): CHOLMOD's supernodal Cholesky,
// converted to the same plain L D L^T arrays as SimplicialLDLT's, solves the same system; its
// factor passes the same load checks as a cache entry; it is the same on every run.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/deformation_gradient.hpp"
#include "skinning/poisson_stitch.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
bool same_arrays(const PoissonFactorView& a, const PoissonFactorView& b) {
  return a.perm.vector() == b.perm.vector() && a.lcol.vector() == b.lcol.vector() &&
         a.lrow.vector() == b.lrow.vector() && a.lval.vector().cwiseEqual(b.lval.vector()).all() &&
         a.dinv.vector().cwiseEqual(b.dinv.vector()).all();
}
}  // namespace

TEST_CASE("CHOLMOD and SimplicialLDLT factors solve the same Poisson system to 1e-10") {
  // ~2,900 vertices: large enough for CHOLMOD to form supernodes with dense blocks.
  const TriMesh m = test::tube(48, 60, 0.5, 4.0);
  const auto L = cotangent_laplacian(m);
  const auto S = test::bend_gradients(m, 0.3, 1.2, 0.2);
  const std::vector<int> pins = {0, 1, 2, 3, 4, 5};
  Eigen::MatrixXd targets(6, 3);
  for (int k = 0; k < 6; ++k) targets.row(k) = m.V.row(pins[k]) + Eigen::RowVector3d(0.2, -0.1, 0.3);
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    const PoissonStitcher eigen(m, L, pins, mode, "", PoissonBackend::kSimplicialLdlt);
    const PoissonStitcher cholmod(m, L, pins, mode, "", PoissonBackend::kCholmodSupernodal);
    CHECK(eigen.factored_by() == PoissonBackend::kSimplicialLdlt);
    CHECK(cholmod.factored_by() == PoissonBackend::kCholmodSupernodal);
    // The two orderings differ (CHOLMOD may pick METIS): the factors are not the same arrays.
    PoissonStats se, sc;
    const Eigen::MatrixXd Xe = eigen.solve(S, targets, &se), Xc = cholmod.solve(S, targets, &sc);
    // Oracle: the residual of L_ff x = b by a sparse product with the system itself, and the
    // agreement of two independent factorizations.
    CHECK(se.relative_residual < 1e-10);
    CHECK(sc.relative_residual < 1e-10);
    CHECK((Xc - Xe).norm() / Xe.norm() < 1e-10);
  }
  // By size: this small system is SimplicialLDLT's (CHOLMOD from kCholmodFromFreeVertices on).
  CHECK(PoissonStitcher(m, L, pins, PinMode::kRootHandle).factored_by() == PoissonBackend::kSimplicialLdlt);
}

TEST_CASE("a CHOLMOD factor passes the load checks of a cached factor and restores bit for bit") {
  const TriMesh m = test::tube(24, 30, 0.4, 3.0);
  const auto L = cotangent_laplacian(m);
  const auto S = test::bend_gradients(m, 0.3, 1.2, 0.2);
  const std::vector<int> pins = {0, 1, 2};
  const PoissonStitcher cholmod(m, L, pins, PinMode::kRootHandle, "", PoissonBackend::kCholmodSupernodal);
  // The restoring constructor runs the checks a loaded cache entry goes through (shapes, index
  // ranges, permutation, strictly lower L, finiteness).
  const PoissonStitcher restored(m, copy_of(cholmod.factor()), pins, PinMode::kRootHandle);
  Eigen::MatrixXd targets(3, 3);
  for (int k = 0; k < 3; ++k) targets.row(k) = m.V.row(pins[k]) + Eigen::RowVector3d(0.1, 0.1, -0.2);
  CHECK(restored.solve(S, targets).cwiseNotEqual(cholmod.solve(S, targets)).count() == 0);
  // And refuses a tampered one as it refuses a tampered SimplicialLDLT factor.
  PoissonFactor bad = copy_of(cholmod.factor());
  bad.perm(0) = bad.perm(1);
  CHECK_THROWS_WITH(PoissonStitcher(m, std::move(bad), pins, PinMode::kRootHandle), Catch::Contains("permutation"));
}

TEST_CASE("a CHOLMOD factorization gives the same arrays on every run") {
  const TriMesh m = test::tube(48, 60, 0.5, 4.0);
  const auto L = cotangent_laplacian(m);
  const PoissonStitcher a(m, L, {0, 1}, PinMode::kRootHandle, "", PoissonBackend::kCholmodSupernodal);
  const PoissonStitcher b(m, L, {0, 1}, PinMode::kRootHandle, "", PoissonBackend::kCholmodSupernodal);
  CHECK(same_arrays(a.factor(), b.factor()));
}
