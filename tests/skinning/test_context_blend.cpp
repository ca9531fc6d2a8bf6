// The context method's per-face kernel (context_blend.hpp). Oracles: a direct evaluation of its
// defining formulas with Eigen's own pieces (AngleAxis for exp(log Q), dense 3x3 products, the
// stitcher's per-face divergence), and the two builds of the kernel against each other bit for bit.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cstring>
#include <random>
#include <stdexcept>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/context_blend.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/poisson_stitch.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {

using RowMatrix3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A random context frame on mesh `m` with D examples: fields, bases (1..8 entries per face over
/// `anchors` anchors, rows summing to 1), anchor weights (rows summing to 1), skeletal rotations.
struct Frame {
  Eigen::MatrixXd fields;   // #F by 9D, less the identity
  SparseWeights bases;
  Eigen::MatrixXd weights;  // #A by D+1
  std::vector<Eigen::Matrix3d> R;
};

Frame random_frame(long faces, int D, int anchors, double rotation_scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  Frame f;
  f.fields.resize(faces, 9 * D);
  for (long m = 0; m < faces; ++m)
    for (int j = 0; j < D; ++j) {
      // Every fourth face turns by up to ~1.7 rad (past the series' 0.5 rad: the closed form, mixed
      // with series lanes in one block); the others by little, as on the human.
      const double scale = m % 4 == 1 ? 1.0 : rotation_scale;
      for (int s = 0; s < 3; ++s) f.fields(m, 9 * j + s) = scale * U(rng);
      for (int s = 3; s < 9; ++s) f.fields(m, 9 * j + s) = 0.2 * U(rng);
    }
  f.bases.offset.assign(1, 0);
  for (long m = 0; m < faces; ++m) {
    const int n = 1 + static_cast<int>(m % 8);
    double sum = 0;
    std::vector<double> w(n);
    for (double& x : w) sum += (x = 0.1 + std::abs(U(rng)));
    for (int e = 0; e < n; ++e) {
      f.bases.bone.push_back(static_cast<int>((m * 7 + e * 13) % anchors));
      f.bases.weight.push_back(w[e] / sum);
    }
    f.bases.offset.push_back(static_cast<int>(f.bases.bone.size()));
  }
  f.weights.resize(anchors, D + 1);
  for (int i = 0; i < anchors; ++i) {
    for (int j = 1; j <= D; ++j) f.weights(i, j) = 0.8 * U(rng);  // extrapolating weights too
    f.weights(i, 0) = 1 - f.weights.row(i).tail(D).sum();
  }
  for (long m = 0; m < faces; ++m)
    f.R.push_back(Eigen::AngleAxisd(3 * U(rng), Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized()).toRotationMatrix());
  return f;
}

/// The defining formulas, face by face: d = id + sum_j w_j (d'_j - id), w_j = sum_i u_i a_ij,
/// M = R exp([log Q]x) S with Eigen's AngleAxis.
std::vector<Eigen::Matrix3d> reference_gradients(const Frame& f, int D) {
  std::vector<Eigen::Matrix3d> M(f.R.size());
  for (size_t m = 0; m < f.R.size(); ++m) {
    Eigen::Matrix<double, 1, 9> d = identity_encoding();
    for (int j = 0; j < D; ++j) {
      double w = 0;
      for (int e = f.bases.offset[m]; e < f.bases.offset[m + 1]; ++e) w += f.bases.weight[e] * f.weights(f.bases.bone[e], j + 1);
      d += w * f.fields.row(static_cast<Eigen::Index>(m)).segment<9>(9 * j);
    }
    const Eigen::Vector3d q = d.head<3>().transpose();
    const Eigen::Matrix3d Q = q.norm() > 0 ? Eigen::AngleAxisd(q.norm(), q.normalized()).toRotationMatrix()
                                           : Eigen::Matrix3d::Identity();
    Eigen::Matrix3d S;
    S << d(3), d(6), d(7), d(6), d(4), d(8), d(7), d(8), d(5);
    M[m] = f.R[m] * Q * S;
  }
  return M;
}

RowMatrix3 kernel_terms(const Frame& f, const PoissonStitcher& ps, ContextKernel kernel) {
  const ContextFaceFields fields = context_face_fields(f.fields, ps.corner_gradients());
  ContextAnchorWeights aw;
  context_anchor_weights(f.weights, aw);
  RowMatrix3 terms = RowMatrix3::Constant(3 * static_cast<long>(f.R.size()), 3, -7.0);
  const long blocks = (static_cast<long>(f.R.size()) + kContextLanes - 1) / kContextLanes;
  // In two calls, split inside the range, as parallel_for splits it.
  blend_context_faces(fields, f.bases, aw, f.R, terms, 0, blocks / 2, kernel);
  blend_context_faces(fields, f.bases, aw, f.R, terms, blocks / 2, blocks, kernel);
  return terms;
}

}  // namespace

TEST_CASE("context kernel: corner terms equal R exp(log Q) S times the corner gradients, for any example count") {
  // 5 x 5 grid, jittered: 50 faces, so the last block is partial (50 = 12 * 4 + 2).
  const TriMesh mesh = test::jittered_grid(5, 5, 0.6);
  REQUIRE(mesh.F.rows() % kContextLanes != 0);
  const PoissonStitcher ps(mesh, cotangent_laplacian(mesh), {0}, PinMode::kTranslation);
  const std::vector<Eigen::Vector3d>& g = ps.corner_gradients();
  for (int D : {1, 3, 4, 5, 8}) {  // padded weight rows, several chunks of kContextLanes examples
    CAPTURE(D);
    const Frame f = random_frame(mesh.F.rows(), D, 11, 0.3, 17u + D);
    const std::vector<Eigen::Matrix3d> M = reference_gradients(f, D);
    const RowMatrix3 terms = kernel_terms(f, ps, ContextKernel::kPortable);
    double worst = 0, scale = 0;
    for (long m = 0; m < mesh.F.rows(); ++m)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Vector3d want = M[m] * g[3 * m + c];
        worst = std::max(worst, (terms.row(3 * m + c).transpose() - want).cwiseAbs().maxCoeff());
        scale = std::max(scale, want.cwiseAbs().maxCoeff());
      }
    CHECK(scale > 0.01);
    CHECK(worst < 1e-13 * std::max(1.0, scale));
  }
}

TEST_CASE("context kernel: the AVX2 build gives the portable build's bits") {
  if (!context_kernel_avx2_supported()) {
    WARN("this CPU has no AVX2: only the portable build runs here");
    RowMatrix3 none;
    CHECK_THROWS_AS(blend_context_faces({}, {}, {}, {}, none, 0, 0, ContextKernel::kAvx2), std::logic_error);
    return;
  }
  const TriMesh mesh = test::jittered_grid(9, 7, 0.6);  // 126 faces: a partial last block
  const PoissonStitcher ps(mesh, cotangent_laplacian(mesh), {0}, PinMode::kTranslation);
  for (int D : {2, 4, 6}) {
    CAPTURE(D);
    const Frame f = random_frame(mesh.F.rows(), D, 23, 0.3, 5u + D);
    const RowMatrix3 a = kernel_terms(f, ps, ContextKernel::kPortable), b = kernel_terms(f, ps, ContextKernel::kAvx2);
    REQUIRE(a.rows() == b.rows());
    CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
    CHECK((a.array() != -7.0).all());  // every corner written
    CHECK(kernel_terms(f, ps, ContextKernel::kAuto).cwiseNotEqual(b).count() == 0);
  }
}

TEST_CASE("stitching from corner terms equals stitching the per-face matrices") {
  const TriMesh mesh = test::tube(12, 10, 0.5, 2.0);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh);
  const std::vector<Eigen::Matrix3d> S = test::bend_gradients(mesh, 0.8, 0.1, 0.2);
  const PoissonStitcher rooted(mesh, L, {0, 1, 2}, PinMode::kRootHandle);
  const std::vector<Eigen::Vector3d>& g = rooted.corner_gradients();
  RowMatrix3 terms(3 * mesh.F.rows(), 3);
  for (long k = 0; k < terms.rows(); ++k) terms.row(k) = (S[k / 3] * g[k]).transpose();
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    const PoissonStitcher ps(mesh, L, {0, 1, 2}, mode);
    Eigen::MatrixXd targets = mesh.V.topRows(3);
    targets.col(0).array() += 0.25;
    PoissonStats a, b;
    const Eigen::MatrixXd Xs = ps.solve(S, targets, &a), Xt = ps.solve_corner_terms(terms, targets, &b);
    CHECK((Xs - Xt).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((Xs - mesh.V).cwiseAbs().maxCoeff() > 0.1);  // the bend moved the tube
    CHECK(b.relative_residual < 1e-10);
  }
  const PoissonStitcher ps(mesh, L, {0}, PinMode::kTranslation);
  CHECK_THROWS_AS(ps.solve_corner_terms(terms.topRows(6), mesh.V.topRows(1)), InternalError);
}
