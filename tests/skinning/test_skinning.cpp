#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/conditioning.hpp"
#include "skinning/deformation_gradient.hpp"
#include "skinning/deformation_quality.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/poisson_stitch.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/skeleton.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()));
}
double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

// A capped tube along z of length 3 with a 3-bone chain and handles at the ends and the middle.
struct Rig {
  TriMesh mesh;
  Skeleton skel;
  Eigen::VectorXi handles;
  Eigen::SparseMatrix<double> L;
  InfluenceFields fields;
};
Rig tube_rig(int nr = 16, int nz = 30, bool middle_handle = true) {
  Rig r;
  test::TubeSkeleton t = test::tube_skeleton(nr, nz, middle_handle);
  r.mesh = std::move(t.mesh);
  r.skel = std::move(t.skel);
  r.handles = std::move(t.handles);
  r.L = cotangent_laplacian(r.mesh);
  r.fields = influence_fields(r.mesh, r.L, r.handles, 3);
  return r;
}
double rel_err(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).norm() / B.norm(); }
}  // namespace

TEST_CASE("log-quaternion blending of two bones with weights (t, 1-t) equals slerp") {
  const Eigen::Quaterniond q0 = about(Eigen::Vector3d(1, 2, 0.5), 70), q1 = about(Eigen::Vector3d(-0.3, 1, 2), 130);
  for (double t : {0.5, 0.6, 0.8, 0.95, 1.0}) {
    SparseWeights w;
    // face 0: bone 0 dominant with t; face 1: bone 1 dominant with weight t, bone 0 with 1-t
    w.offset = {0, 2, 4};
    w.bone = {0, 1, 1, 0};
    w.weight = {t, 1 - t, t, 1 - t};
    const auto R = blend_rotations(w, {q0, q1});
    // Eigen's slerp(s, other) is this at s = 0: the oracle is independent of our log/exp maps
    REQUIRE(angle_between(R[0], q0.slerp(1 - t, q1).toRotationMatrix()) < 1e-12);
    REQUIRE(angle_between(R[1], q1.slerp(1 - t, q0).toRotationMatrix()) < 1e-12);
  }
}

TEST_CASE("relative blending is invariant to a common rotation of all bones (section 2.3.2)") {
  SparseWeights w;
  w.offset = {0, 3};
  w.bone = {2, 0, 1};
  w.weight = {0.5, 0.3, 0.2};
  std::vector<Eigen::Quaterniond> q = {about(Eigen::Vector3d::UnitX(), 40), about(Eigen::Vector3d::UnitY(), 100),
                                       about(Eigen::Vector3d(1, 1, 1), 60)};
  const Eigen::Quaterniond G = about(Eigen::Vector3d(0.2, -1, 0.4), 150);
  std::vector<Eigen::Quaterniond> gq;
  for (auto& x : q) gq.push_back(G * x);
  const auto R = blend_rotations(w, q), GR = blend_rotations(w, gq);
  REQUIRE(angle_between(G.toRotationMatrix() * R[0], GR[0]) < 1e-12);
}

TEST_CASE("the identity pose returns the rest mesh: Poisson (both pin modes), LBS, DQS") {
  Rig r = tube_rig();
  const std::vector<Eigen::Quaterniond> id(3, Eigen::Quaterniond::Identity());
  const BoneTransforms T = forward_kinematics(r.skel, id);
  const SparseWeights fw = face_fields(r.mesh.F, r.fields.W, 0.95);
  const auto S = blend_rotations(fw, bone_rotations(T));
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    PoissonStitcher ps(r.mesh, r.L, handle_vertices(r.handles, 0), mode);
    PoissonStats st;
    const Eigen::MatrixXd X = ps.solve(S, ps.rigid_pin_targets(T[0]), &st);
    REQUIRE(rel_err(X, r.mesh.V) < 1e-12);
    REQUIRE(st.relative_residual < 1e-12);
  }
  const SparseWeights vw = truncate_weights(r.fields.W, 1.0);
  REQUIRE(rel_err(linear_blend_skinning(r.mesh.V, vw, T), r.mesh.V) < 1e-12);
  REQUIRE(rel_err(dual_quaternion_skinning(r.mesh.V, vw, T), r.mesh.V) < 1e-12);
}

TEST_CASE("a rigid pose of the whole skeleton moves the mesh rigidly: Poisson (both pin modes), LBS, DQS") {
  Rig r = tube_rig();
  // Rotating the root bone and leaving children at identity RELATIVE rotation rotates every bone
  // alike; with the root translation the whole skeleton moves by x -> R x + t (joint 0 at origin).
  const Eigen::Quaterniond q = about(Eigen::Vector3d(0.3, -0.5, 0.8), 117);
  const Eigen::Vector3d t(0.4, -2, 1.5);
  std::vector<Eigen::Quaterniond> pose = {q, Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity()};
  const BoneTransforms T = forward_kinematics(r.skel, pose, t);
  const Eigen::MatrixXd expect = ((r.mesh.V * q.toRotationMatrix().transpose()).rowwise() + t.transpose());
  const auto S = blend_rotations(face_fields(r.mesh.F, r.fields.W, 0.95), bone_rotations(T));
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    PoissonStitcher ps(r.mesh, r.L, handle_vertices(r.handles, 0), mode);
    REQUIRE(rel_err(ps.solve(S, ps.rigid_pin_targets(T[0])), expect) < 1e-10);
  }
  const SparseWeights vw = truncate_weights(r.fields.W, 1.0);
  REQUIRE(rel_err(linear_blend_skinning(r.mesh.V, vw, T), expect) < 1e-10);
  REQUIRE(rel_err(dual_quaternion_skinning(r.mesh.V, vw, T), expect) < 1e-10);
}

TEST_CASE("an affine field of gradients is integrated exactly, pins placed by the same map") {
  // Oracle: x -> A x + c has gradient A on every face; eq. 2.3 must return it (both modes).
  Rig r = tube_rig(12, 12);
  Eigen::Matrix3d A;
  A << 1.1, 0.2, -0.3, 0.1, 0.8, 0.25, -0.2, 0.3, 1.3;
  const Eigen::Vector3d c(1, 2, 3);
  const Eigen::MatrixXd expect = (r.mesh.V * A.transpose()).rowwise() + c.transpose();
  const std::vector<Eigen::Matrix3d> S(r.mesh.F.rows(), A);
  const std::vector<int> pins = handle_vertices(r.handles, 0);
  Eigen::MatrixXd targets(pins.size(), 3);
  for (size_t k = 0; k < pins.size(); ++k) targets.row(k) = expect.row(pins[k]);
  for (PinMode mode : {PinMode::kRootHandle, PinMode::kTranslation}) {
    PoissonStitcher ps(r.mesh, r.L, pins, mode);
    REQUIRE(rel_err(ps.solve(S, targets), expect) < 1e-12);
  }
}

TEST_CASE("exact example gradients reproduce the example with the centroid pin, not with a rigid handle") {
  // The defining property of docs/DESIGN.md section 1: deformation_gradients of a posed shape, stitched,
  // give that shape back. A nonlinear bend + bulge: no single rigid motion of the root handle fits.
  Rig r = tube_rig();
  Eigen::MatrixXd D = r.mesh.V;
  for (int v = 0; v < D.rows(); ++v) {
    const double z = r.mesh.V(v, 2), a = 0.4 * z;
    const double s = 1 + 0.2 * std::sin(z);
    const double x = s * r.mesh.V(v, 0), y = s * r.mesh.V(v, 1);
    D.row(v) << x * std::cos(a) + z * std::sin(a), y, -x * std::sin(a) + z * std::cos(a);
  }
  const auto S = deformation_gradients(r.mesh.V, D, r.mesh.F);
  const std::vector<int> pins = handle_vertices(r.handles, 0);
  Eigen::MatrixXd targets(pins.size(), 3);
  for (size_t k = 0; k < pins.size(); ++k) targets.row(k) = D.row(pins[k]);
  PoissonStitcher tr(r.mesh, r.L, pins, PinMode::kTranslation);
  PoissonStats st;
  REQUIRE(rel_err(tr.solve(S, targets, &st), D) < 1e-11);
  REQUIRE(st.relative_residual < 1e-12);
  // pins at the exact positions also reproduce; a rigid root motion cannot
  PoissonStitcher rh(r.mesh, r.L, pins, PinMode::kRootHandle);
  REQUIRE(rel_err(rh.solve(S, targets), D) < 1e-11);
  REQUIRE(rel_err(rh.solve(S, rh.rigid_pin_targets(Eigen::Affine3d::Identity())), D) > 1e-4);
}

TEST_CASE("Poisson stitching keeps a twisted tube's volume where LBS collapses") {
  // handles only at the two ends: the twist spreads over 2.4 lengths (bone 1 has no handle)
  Rig r = tube_rig(16, 30, false);
  REQUIRE(r.fields.bones_without_handle == std::vector<int>{1});
  // twist the tip bone 180 degrees about the tube axis
  std::vector<Eigen::Quaterniond> pose(3, Eigen::Quaterniond::Identity());
  pose[2] = about(Eigen::Vector3d::UnitZ(), 179);
  const BoneTransforms T = forward_kinematics(r.skel, pose);
  PoissonStitcher ps(r.mesh, r.L, handle_vertices(r.handles, 0), PinMode::kRootHandle);
  const Eigen::MatrixXd P = ps.solve(blend_rotations(face_fields(r.mesh.F, r.fields.W), bone_rotations(T)),
                                     ps.rigid_pin_targets(T[0]));
  const Eigen::MatrixXd B = linear_blend_skinning(r.mesh.V, truncate_weights(r.fields.W, 1.0), T);
  const double v0 = signed_volume(r.mesh.V, r.mesh.F);
  REQUIRE(v0 > 0);
  const double vp = signed_volume(P, r.mesh.F) / v0, vb = signed_volume(B, r.mesh.F) / v0;
  const double ep = min_edge_length_ratio(r.mesh.V, P, r.mesh.F), eb = min_edge_length_ratio(r.mesh.V, B, r.mesh.F);
  WARN("volume ratio poisson " << vp << " lbs " << vb << "; min edge ratio poisson " << ep << " lbs " << eb);
  // Measured: poisson 0.76 / edges 0.82, lbs 0.42 / edges 0.009. Rotation-only gradients carry no
  // twist shear (a helix edge is longer than the axial edge it replaces), so the stitched tube
  // shortens a little; LBS collapses to a candy wrapper.
  REQUIRE(vp > 0.7);
  REQUIRE(vb < 0.5);
  REQUIRE(ep > 0.7);
  REQUIRE(eb < 0.05);
}

TEST_CASE("Poisson stitcher input errors are clear") {
  Rig r = tube_rig(8, 6);
  CHECK_THROWS_WITH(PoissonStitcher(r.mesh, r.L, {}, PinMode::kTranslation), Catch::Contains("at least one pinned"));
  CHECK_THROWS_WITH(PoissonStitcher(r.mesh, r.L, {1, 1}, PinMode::kTranslation), Catch::Contains("pinned twice"));
  PoissonStitcher ps(r.mesh, r.L, {0, 1}, PinMode::kRootHandle);
  CHECK_THROWS_WITH(ps.solve(std::vector<Eigen::Matrix3d>(3), Eigen::MatrixXd::Zero(2, 3)),
                    Catch::Contains("3 face gradients"));
  CHECK_THROWS_WITH(ps.solve(std::vector<Eigen::Matrix3d>(r.mesh.F.rows()), Eigen::MatrixXd::Zero(3, 3)),
                    Catch::Contains("2 pins"));
}

TEST_CASE("conditioning of the reduced Laplacian matches dense eigenvalues") {
  const TriMesh m = test::jittered_grid(12, 10, 0.6);
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  std::vector<int> pinned;
  for (int j = 0; j <= 10; ++j) pinned.push_back(j * 13);  // left column
  const Conditioning c = reduced_laplacian_conditioning(L, pinned);
  // oracle: dense symmetric eigensolver on the same reduced matrix
  std::vector<int> keep;
  for (int v = 0; v < m.V.rows(); ++v)
    if (v % 13 != 0) keep.push_back(v);
  const Eigen::MatrixXd D(L);
  Eigen::MatrixXd R(keep.size(), keep.size());
  for (size_t i = 0; i < keep.size(); ++i)
    for (size_t j = 0; j < keep.size(); ++j) R(i, j) = D(keep[i], keep[j]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(R);
  const double lmin = es.eigenvalues()(0), lmax = es.eigenvalues()(keep.size() - 1);
  REQUIRE(c.converged);
  REQUIRE(std::abs(c.lambda_min - lmin) < 1e-7 * lmin);
  REQUIRE(std::abs(c.lambda_max - lmax) < 1e-7 * lmax);
  REQUIRE(std::abs(c.ratio - lmax / lmin) < 1e-6 * lmax / lmin);
  REQUIRE(c.ratio < kConditionWarning);
}

TEST_CASE("with unwrapping hints a 360-degree relative twist blends through a full turn") {
  // Oracle: weights (0.75, 0.25) of bones at 0 and 360 deg about z give a quarter of the turn.
  SparseWeights w;
  w.offset = {0, 2, 4};
  w.bone = {0, 1, 0, 1};
  w.weight = {0.75, 0.25, 0.5, 0.5};
  const Eigen::Vector3d full(0, 0, 2 * M_PI);
  const std::vector<Eigen::Quaterniond> q = {Eigen::Quaterniond::Identity(), quaternion_from_rotation_vector(full)};
  const std::vector<Eigen::Vector3d> hint = {Eigen::Vector3d::Zero(), full};
  const auto R = blend_rotations(w, q, &hint);
  REQUIRE(angle_between(R[0], Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()) < 1e-12);
  REQUIRE(angle_between(R[1], Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix()) < 1e-7);
  // quaternions alone cannot tell 360 from 0
  const auto R0 = blend_rotations(w, q);
  REQUIRE(angle_between(R0[0], Eigen::Matrix3d::Identity()) < 1e-12);
  // hints from a rotation-vector pose down a chain: child adds to parent
  Rig r = tube_rig(8, 6);
  Eigen::MatrixXd rv = Eigen::MatrixXd::Zero(3, 3);
  rv.row(1) << 0, 0, M_PI;
  rv.row(2) << 0, 0, M_PI;
  const auto a = unwrapped_rotation_vectors(r.skel, rv);
  REQUIRE((a[2] - full).norm() < 1e-15);
  // 200 deg about z vs hint of 200 deg picks the long branch, not -160
  const Eigen::Vector3d v = rotation_vector_near(quaternion_from_rotation_vector(Eigen::Vector3d(0, 0, 3.49)),
                                                 Eigen::Vector3d(0, 0, 3.49));
  REQUIRE((v - Eigen::Vector3d(0, 0, 3.49)).norm() < 1e-12);
}
