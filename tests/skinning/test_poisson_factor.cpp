// The Poisson factor as plain arrays (what the stage cache stores, issue 10): a stitcher restored
// from factor() solves exactly as the one that factored, and a factor that does not fit is refused.
// Also the face fields built row by row against the former dense path (stable sort of each row).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/deformation_gradient.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/poisson_stitch.hpp"
#include "skinning/sparse_weights.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {

// The truncation as it was (dense rows, std::stable_sort), the reference for truncate_rows.
SparseWeights reference_truncation(const Eigen::MatrixXd& W, double cutoff) {
  SparseWeights s;
  std::vector<int> idx(W.cols());
  for (long r = 0; r < W.rows(); ++r) {
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return W(r, a) > W(r, b); });
    const size_t start = s.bone.size();
    double sum = 0;
    for (int k : idx) {
      const double w = W(r, k);
      if (w == 0.0) continue;
      if (cutoff < 1 && (sum >= cutoff || w < 0)) break;
      s.bone.push_back(k);
      s.weight.push_back(w);
      sum += w;
    }
    if (cutoff < 1 && sum > 0)
      for (size_t e = start; e < s.weight.size(); ++e) s.weight[e] /= sum;
    s.offset.push_back(static_cast<int>(s.bone.size()));
  }
  return s;
}
}  // namespace

TEST_CASE("a stitcher restored from its factor solves bit for bit as the one that factored") {
  const TriMesh m = test::tube(12, 20, 0.4, 3.0);
  const auto L = cotangent_laplacian(m);
  const auto S = test::bend_gradients(m, 0.4, 1.1, 0.1);
  const std::vector<int> pins = {0, 1, 2, 3};
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    const PoissonStitcher fresh(m, L, pins, mode);
    const PoissonStitcher restored(m, copy_of(fresh.factor()), pins, mode);
    const PoissonStitcher viewing(m, fresh.factor(), pins, mode);  // views into fresh's arrays, no copy
    CHECK(viewing.factor().lval.data == fresh.factor().lval.data);
    Eigen::MatrixXd targets(4, 3);
    for (int k = 0; k < 4; ++k) targets.row(k) = m.V.row(pins[k]) + Eigen::RowVector3d(0.1, -0.2, 0.3);
    PoissonStats a, b;
    const Eigen::MatrixXd Xa = fresh.solve(S, targets, &a), Xb = restored.solve(S, targets, &b);
    CHECK(Xa.cwiseNotEqual(Xb).count() == 0);
    CHECK(viewing.solve(S, targets).cwiseNotEqual(Xa).count() == 0);
    CHECK(a.relative_residual == b.relative_residual);
    CHECK(a.relative_residual < 1e-10);
    CHECK(restored.factor_nonzeros() == fresh.factor_nonzeros());
  }
}

TEST_CASE("a factor that does not fit the mesh and pins is refused with the reason") {
  const TriMesh m = test::tube(8, 10, 0.4, 3.0);
  const auto L = cotangent_laplacian(m);
  const PoissonStitcher fresh(m, L, {0, 1}, PinMode::kRootHandle);
  const auto refused = [&](const std::function<void(PoissonFactor&)>& edit, const std::string& why) {
    PoissonFactor f = copy_of(fresh.factor());
    edit(f);
    CHECK_THROWS_WITH(PoissonStitcher(m, std::move(f), {0, 1}, PinMode::kRootHandle), Catch::Contains(why));
  };
  refused([](PoissonFactor& f) { f.perm(0) = f.perm(1); }, "permutation");
  refused([](PoissonFactor& f) { f.lrow(0) = 1 << 20; }, "strictly lower");
  refused([](PoissonFactor& f) { f.lval(2) = std::nan(""); }, "non-finite");
  refused([](PoissonFactor& f) { f.dinv.conservativeResize(f.dinv.size() - 1); }, "size");
  refused([](PoissonFactor& f) { f.Lff.coeffRef(0, 0) = std::numeric_limits<double>::infinity(); }, "L_ff");
  // Another pin set has another number of free vertices: its factor does not fit.
  CHECK_THROWS_AS(PoissonStitcher(m, copy_of(fresh.factor()), {0}, PinMode::kRootHandle), RuntimeFailure);
  // Bad input stays an input error on the restoring path too.
  CHECK_THROWS_AS(PoissonStitcher(m, copy_of(fresh.factor()), {0, 0}, PinMode::kRootHandle), InputError);
}

TEST_CASE("face fields built row by row equal the truncation of the dense face averages") {
  const TriMesh m = test::tube(10, 12, 0.4, 3.0);
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(m.V.rows(), 6).cwiseAbs();
  // Ties (equal weights, exact zeros) must keep increasing bone order as std::stable_sort did.
  for (int v = 0; v < W.rows(); v += 3) W(v, 4) = W(v, 1);
  for (int v = 0; v < W.rows(); v += 5) W(v, 2) = 0;
  for (int v = 0; v < W.rows(); ++v) W.row(v) /= W.row(v).sum();
  for (double cutoff : {0.5, 0.95, 1.0}) {
    const SparseWeights got = face_fields(m.F, W, cutoff), want = reference_truncation(face_averages(m.F, W), cutoff);
    CHECK(got.offset == want.offset);
    CHECK(got.bone == want.bone);
    CHECK(got.weight == want.weight);
    const SparseWeights gv = truncate_weights(W, cutoff), wv = reference_truncation(W, cutoff);
    CHECK(gv.bone == wv.bone);
    CHECK(gv.weight == wv.weight);
  }
}
