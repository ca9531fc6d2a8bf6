// The anchors' vertex-space fit (anchor_vertex_fit.hpp) and the linear parts of the Poisson stitch
// it runs through. Oracles: central finite differences of the decoded transform (eq. 2.4), the
// dot-product identity <D S, y> = <S, D^T y> and the symmetry of the reduced solve, the stitch
// itself (solve() = solve_reduced(divergence()) up to one translation per component), and a fit
// whose answer is known: an example stitched from known fields, reached again from perturbed values.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <random>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/anchor_selection.hpp"
#include "skinning/anchor_vertex_fit.hpp"
#include "skinning/example_encoding.hpp"
#include "skinning/skeletal_deformer.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
using TubeRig = test::TubeSkeleton;
TubeRig tube_rig(int nr = 12, int nz = 20) { return test::tube_skeleton(nr, nz); }
double frobenius_dot(const std::vector<Eigen::Matrix3d>& A, const std::vector<Eigen::Matrix3d>& B) {
  double s = 0;
  for (size_t f = 0; f < A.size(); ++f) s += (A[f].array() * B[f].array()).sum();
  return s;
}
/// Smooth example fields on the tube's faces: a twist about z growing along the tube, a stretch.
Eigen::MatrixXd smooth_fields(const TriMesh& m) {
  Eigen::MatrixXd d(m.F.rows(), 9);
  for (int f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    const double z = c(2) / 3.0;
    d.row(f) << 0.3 * z * c(0), 0.1 * z, 0.4 * z, 1 + 0.2 * z, 1 - 0.1 * z, 1 + 0.15 * z * z, 0.05 * z, 0, -0.04 * z;
  }
  return d;
}
/// An example the fit must reach: smooth_fields decoded (eq. 2.4), turned by the pose's face
/// rotations and stitched.
struct StitchedExample {
  BoneTransforms T;
  std::vector<Eigen::Matrix3d> R;  ///< #F face rotations at the pose
  Eigen::MatrixXd truth;           ///< #F by 9 fields
  Eigen::MatrixXd example;         ///< #V by 3 stitched vertices
};
StitchedExample stitched_example(const SkeletalDeformer& rig, const Skeleton& skel, const TriMesh& mesh,
                                 const std::vector<Eigen::Quaterniond>& pose) {
  StitchedExample e;
  e.T = forward_kinematics(skel, pose);
  e.R = rig.face_rotations(e.T);
  e.truth = smooth_fields(mesh);
  std::vector<Eigen::Matrix3d> G(mesh.F.rows());
  for (long f = 0; f < mesh.F.rows(); ++f)
    G[f] = rotation_times_decoded(e.R[f], Eigen::Matrix<double, 1, 9>(e.truth.row(f)).data());
  e.example = rig.stitch(G, e.T);
  return e;
}
}  // namespace

TEST_CASE("decoded transform derivative: central differences of exp([r]x) S, small and large turns") {
  for (double scale : {0.0, 1e-3, 0.3, 1.4}) {
    const double d[9] = {0.7 * scale, -0.4 * scale, 0.5 * scale, 1.1, 0.9, 1.05, 0.1, -0.05, 0.02};
    for (int k = 0; k < 9; ++k) {
      double e[9] = {}, dp[9], dm[9];
      e[k] = 1;
      const double h = 1e-6;
      for (int i = 0; i < 9; ++i) dp[i] = d[i] + h * e[i], dm[i] = d[i] - h * e[i];
      // The symmetric parametrisation: an off-diagonal scalar moves two entries of S.
      const Eigen::Matrix3d fd = (decode_transform(dp) - decode_transform(dm)) / (2 * h);
      CHECK((decoded_transform_derivative(d, e) - fd).norm() < 1e-8);
    }
  }
}

TEST_CASE("Poisson stitch parts: divergence adjoint, symmetric reduced solve, solve() = solve_reduced(div) + translation") {
  const TubeRig r = tube_rig();
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  const long nf = r.mesh.F.rows(), nv = r.mesh.V.rows();
  std::vector<Eigen::Matrix3d> S(nf);
  for (auto& s : S) s = Eigen::Matrix3d::NullaryExpr([&] { return n(rng); });
  Eigen::MatrixXd y = Eigen::MatrixXd::NullaryExpr(nv, 3, [&] { return n(rng); });
  Eigen::MatrixXd y2 = Eigen::MatrixXd::NullaryExpr(nv, 3, [&] { return n(rng); });
  for (PinMode mode : {PinMode::kTranslation, PinMode::kRootHandle}) {
    const SkeletalDeformer rig(r.mesh, r.skel, r.handles, SkinningOptions{0.95, mode, -1});
    const PoissonStitcher& st = rig.stitcher();
    const Eigen::MatrixXd b = st.divergence(S);
    const double lhs = (b.array() * y.array()).sum(), rhs = frobenius_dot(S, st.divergence_adjoint(y));
    CHECK(std::abs(lhs - rhs) < 1e-10 * std::abs(lhs));
    const double s12 = (st.solve_reduced(y).array() * y2.array()).sum();
    const double s21 = (y.array() * st.solve_reduced(y2).array()).sum();
    CHECK(std::abs(s12 - s21) < 1e-9 * std::abs(s12));
    // A pure gradient stitch: the zero-target solve differs from the reduced one by a translation.
    const Eigen::MatrixXd X = st.solve(S, Eigen::MatrixXd::Zero(st.pins().size(), 3));
    const Eigen::MatrixXd diff = X - st.solve_reduced(b);
    CHECK((diff.rowwise() - diff.row(0)).cwiseAbs().maxCoeff() < 1e-9 * X.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("vertex-space fit: every face an anchor, perturbed values return to the fields that made the example") {
  const TubeRig r = tube_rig();
  const SkeletalDeformer rig(r.mesh, r.skel, r.handles, SkinningOptions{0.95, PinMode::kTranslation, -1});
  const std::vector<Eigen::Quaterniond> pose = {Eigen::Quaterniond::Identity(),
                                                Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX())),
                                                Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()))};
  const StitchedExample ex = stitched_example(rig, r.skel, r.mesh, pose);
  const BoneTransforms& T = ex.T;
  const std::vector<Eigen::Matrix3d>& R = ex.R;
  const Eigen::MatrixXd &truth = ex.truth, &example = ex.example;
  const long nf = r.mesh.F.rows();
  SparseWeights identity;
  for (long f = 0; f < nf; ++f) identity.bone.push_back(static_cast<int>(f)), identity.weight.push_back(1.0),
                                identity.offset.push_back(static_cast<int>(f + 1));
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.02);
  const Eigen::MatrixXd start = truth + Eigen::MatrixXd::NullaryExpr(nf, 9, [&] { return n(rng); });
  const VertexFitResult fit = fit_anchor_values_to_vertices(rig, T, R, identity, start, example, {4, 30});
  CHECK(fit.start_rms > 1e-3);
  CHECK(fit.steps >= 1);
  CHECK(fit.rms < 0.05 * fit.start_rms);
  // The exact fields are a fixed point: no step is taken from them and the error stays at rounding.
  const VertexFitResult exact = fit_anchor_values_to_vertices(rig, T, R, identity, truth, example, {2, 10});
  CHECK(exact.start_rms < 1e-12);
  CHECK(exact.rms <= exact.start_rms);
}

TEST_CASE("vertex-space fit through truncated bases: never worse than its start, better than the field fit") {
  const TubeRig r = tube_rig(40, 60);  // > 4096 faces: the per-face loops split into chunks
  const SkeletalDeformer rig(r.mesh, r.skel, r.handles, SkinningOptions{0.95, PinMode::kTranslation, -1});
  const std::vector<Eigen::Quaterniond> pose = {Eigen::Quaterniond::Identity(),
                                                Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX())),
                                                Eigen::Quaterniond::Identity()};
  const StitchedExample ex = stitched_example(rig, r.skel, r.mesh, pose);
  const BoneTransforms& T = ex.T;
  const std::vector<Eigen::Matrix3d>& R = ex.R;
  const Eigen::MatrixXd &truth = ex.truth, &example = ex.example;
  const long nf = r.mesh.F.rows();
  const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(r.mesh.F);
  std::vector<int> anchors;
  for (long f = 0; f < nf; f += 97) anchors.push_back(static_cast<int>(f));
  const SparseWeights u = harmonic_bases(L, anchors, 0.95, kMaxBasisEntries);
  const int A = static_cast<int>(anchors.size());
  Eigen::MatrixXd sampled(A, 9);  // the thesis's values: the anchor faces' own
  for (int i = 0; i < A; ++i) sampled.row(i) = truth.row(anchors[i]);
  set_thread_count(1);
  const VertexFitResult serial = fit_anchor_values_to_vertices(rig, T, R, u, sampled, example);
  set_thread_count(4);
  const VertexFitResult fit = fit_anchor_values_to_vertices(rig, T, R, u, sampled, example);
  set_thread_count(0);
  REQUIRE(nf > 4096);
  CHECK(fit.values == serial.values);  // bitwise: no sums across threads
  CHECK(fit.rms <= fit.start_rms);
  CHECK(fit.rms < 0.7 * fit.start_rms);
  // The reported error is the stitch's: recomputed from the returned values.
  const Eigen::MatrixXd d = reconstruct_from_bases(u, fit.values);
  std::vector<Eigen::Matrix3d> G(nf);
  for (long f = 0; f < nf; ++f) G[f] = rotation_times_decoded(R[f], Eigen::Matrix<double, 1, 9>(d.row(f)).data());
  Eigen::MatrixXd e = rig.stitch(G, T) - example;
  e.rowwise() -= e.colwise().mean();
  CHECK(std::sqrt(e.squaredNorm() / double(e.rows())) == Approx(fit.rms).epsilon(1e-9));
}

TEST_CASE("batched vertex fit: each example's result is the bytes of its own fit, whatever the others do") {
  const TubeRig r = tube_rig();
  const SkeletalDeformer rig(r.mesh, r.skel, r.handles, SkinningOptions{0.95, PinMode::kTranslation, -1});
  const std::vector<Eigen::Quaterniond> bent = {Eigen::Quaterniond::Identity(),
                                                Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitX())),
                                                Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()))};
  const std::vector<Eigen::Quaterniond> twisted = {Eigen::Quaterniond::Identity(),
                                                   Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitZ())),
                                                   Eigen::Quaterniond::Identity()};
  const StitchedExample a = stitched_example(rig, r.skel, r.mesh, bent), b = stitched_example(rig, r.skel, r.mesh, twisted);
  const long nf = r.mesh.F.rows();
  const Eigen::SparseMatrix<double> L = dual_uniform_laplacian(r.mesh.F);
  std::vector<int> anchors;
  for (long f = 0; f < nf; f += 13) anchors.push_back(static_cast<int>(f));
  const SparseWeights u = harmonic_bases(L, anchors, 0.95, kMaxBasisEntries);
  const int A = static_cast<int>(anchors.size());
  Eigen::MatrixXd sa(A, 9), sb(A, 9);
  for (int i = 0; i < A; ++i) sa.row(i) = a.truth.row(anchors[i]), sb.row(i) = b.truth.row(anchors[i]);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0, 0.05);
  const Eigen::MatrixXd sa2 = sa + Eigen::MatrixXd::NullaryExpr(A, 9, [&] { return n(rng); });
  // Fits that stop at different steps: the third's target is the stitch of its own start (nothing to
  // gain), so it stops while the others go on.
  const Eigen::MatrixXd d = reconstruct_from_bases(u, sa);
  std::vector<Eigen::Matrix3d> G(nf);
  for (long f = 0; f < nf; ++f) G[f] = rotation_times_decoded(a.R[f], Eigen::Matrix<double, 1, 9>(d.row(f)).data());
  const Eigen::MatrixXd reachable = rig.stitch(G, a.T);
  const VertexFitOptions options{3, 12};
  const VertexFitResult one = fit_anchor_values_to_vertices(rig, a.T, a.R, u, sa2, a.example, options);
  const VertexFitResult two = fit_anchor_values_to_vertices(rig, b.T, b.R, u, sb, b.example, options);
  const VertexFitResult three = fit_anchor_values_to_vertices(rig, a.T, a.R, u, sa, reachable, options);
  const std::vector<VertexFitResult> batch = fit_anchor_values_to_vertices(
      rig, {{&a.T, &a.R, &sa2, &a.example}, {&b.T, &b.R, &sb, &b.example}, {&a.T, &a.R, &sa, &reachable}}, u, options);
  REQUIRE(batch.size() == 3);
  const VertexFitResult* single[3] = {&one, &two, &three};
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    CHECK(batch[k].values == single[k]->values);  // bitwise
    CHECK(batch[k].rms == single[k]->rms);
    CHECK(batch[k].start_rms == single[k]->start_rms);
    CHECK(batch[k].steps == single[k]->steps);
  }
  CHECK(one.steps >= 1);
  CHECK(one.rms < one.start_rms);
  CHECK(three.steps < one.steps);  // the lockstep carries on without a fit that stopped
  CHECK_THROWS_AS(
      fit_anchor_values_to_vertices(rig, std::vector<VertexFitExample>(5, {&a.T, &a.R, &sa, &a.example}), u),
      InternalError);
}
