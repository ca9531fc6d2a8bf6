// Poses beyond rotation (bone_stretch.hpp, forward_kinematics with BoneLocalTRS, the methods'
// handling of translation and scale): every oracle is a closed form.
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.hpp"
#include "skinning/blend_skinning.hpp"
#include "skinning/bone_stretch.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/skeletal_deformer.hpp"
#include "skinning/skeleton.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()));
}
double max_diff(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).cwiseAbs().maxCoeff(); }
Eigen::Matrix3d spd(double a, double b, double c, const Eigen::Quaterniond& frame) {
  const Eigen::Matrix3d V = frame.toRotationMatrix();
  return V * Eigen::Vector3d(a, b, c).asDiagonal() * V.transpose();
}
SparseWeights two_bone_face(double t) {
  SparseWeights w;
  w.offset = {0, 2};
  w.bone = {0, 1};
  w.weight = {t, 1 - t};
  return w;
}
BoneStretches stretches_of(const std::vector<Eigen::Matrix3d>& S) {
  BoneStretches s;
  for (const Eigen::Matrix3d& m : S) {
    s.stretch.push_back(m);
    s.log_stretch.push_back(log_spd(m));
  }
  return s;
}
BoneLocalTRS no_local(int bones) {
  BoneLocalTRS l;
  l.translations = Eigen::MatrixXd::Zero(bones, 3);
  l.scales = Eigen::MatrixXd::Ones(bones, 3);
  return l;
}
/// The tube rig of synthetic.hpp with its deformer.
struct TubeRig {
  test::TubeSkeleton t = test::tube_skeleton(16, 30);
  std::vector<Eigen::Quaterniond> id = std::vector<Eigen::Quaterniond>(3, Eigen::Quaterniond::Identity());
};
}  // namespace

TEST_CASE("polar decomposition of a bone's linear part: A = R S, R a rotation, S symmetric positive") {
  const Eigen::Matrix3d A = about(Eigen::Vector3d(1, -2, 0.5), 130).toRotationMatrix() *
                            spd(2.0, 0.5, 1.3, about(Eigen::Vector3d(0.3, 1, 1), 40));
  Eigen::Matrix3d R, S;
  bone_polar(A, R, S);
  CHECK(max_diff(R * S, A) < 1e-13);
  CHECK(max_diff(R.transpose() * R, Eigen::Matrix3d::Identity()) < 1e-13);
  CHECK(R.determinant() > 0);
  CHECK(max_diff(S, S.transpose()) < 1e-15);
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().minCoeff() > 0);
  CHECK(is_rotation(R));
  CHECK_FALSE(is_rotation(A));
  // A mirror has no rotation: refused, never a NaN.
  CHECK_THROWS_AS(bone_polar(-Eigen::Matrix3d::Identity(), R, S), InputError);
  CHECK_THROWS_AS(bone_polar(Eigen::Matrix3d::Zero(), R, S), InputError);
}

TEST_CASE("log-space stretch blend: closed forms") {
  const Eigen::Matrix3d S = spd(2.0, 0.7, 1.5, about(Eigen::Vector3d(1, 1, 0), 25));
  CHECK(max_diff(exp_symmetric(log_spd(S)), S) < 1e-13);
  // Two equal stretches blend to that stretch at any weights.
  for (double t : {0.5, 0.8, 0.97}) CHECK(max_diff(blend_stretches(two_bone_face(t), stretches_of({S, S}))[0], S) < 1e-13);
  // S and S^-1 at 1/2: the identity.
  CHECK(max_diff(blend_stretches(two_bone_face(0.5), stretches_of({S, Eigen::Matrix3d(S.inverse())}))[0],
                 Eigen::Matrix3d::Identity()) < 1e-13);
  // Commuting stretches: the weighted geometric mean of the scale factors.
  const Eigen::Matrix3d A = Eigen::Vector3d(2, 3, 0.5).asDiagonal(), B = Eigen::Vector3d(8, 1, 0.5).asDiagonal();
  const double t = 0.3;
  const Eigen::Matrix3d expect = Eigen::Vector3d(std::pow(2, t) * std::pow(8, 1 - t), std::pow(3, t), 0.5).asDiagonal();
  CHECK(max_diff(blend_stretches(two_bone_face(t), stretches_of({A, B}))[0], expect) < 1e-13);
  // A face of one bone is that bone's stretch itself; a face of none the identity.
  SparseWeights w;
  w.offset = {0, 1, 1};
  w.bone = {1};
  w.weight = {1.0};
  const auto one = blend_stretches(w, stretches_of({A, B}));
  CHECK(one[0] == B);
  CHECK(one[1] == Eigen::Matrix3d::Identity());
}

TEST_CASE("exp_symmetric: the series with scaling and squaring against closed forms and the eigen route") {
  // A diagonal matrix in a rotated frame: exp is the same frame with exp of each entry, for every
  // scale of norm the series meets (no squaring, a few squarings, the eigen fallback beyond 64).
  const Eigen::Quaterniond frame = about(Eigen::Vector3d(0.4, -1, 0.7), 37);
  for (double scale : {1e-9, 1e-6, 1e-3, 0.1, 0.45, 0.6, 1.0, 3.0, 10.0, 30.0, 63.0, 100.0}) {
    const Eigen::Vector3d l = scale * Eigen::Vector3d(1.0, -0.35, 0.6);
    const Eigen::Matrix3d L = spd(l(0), l(1), l(2), frame);
    const Eigen::Matrix3d expect = spd(std::exp(l(0)), std::exp(l(1)), std::exp(l(2)), frame);
    const Eigen::Matrix3d E = exp_symmetric(L);
    INFO("scale " << scale);
    // Relative to the largest eigenvalue: the frame's own rounding (1e-16 of L) grows with |L|.
    CHECK(max_diff(E, expect) <= 1e-14 * std::max(1.0, scale) * std::exp(scale));
    CHECK(max_diff(E, exp_symmetric_eigen(L)) <= 1e-14 * std::max(1.0, scale) * std::exp(scale));
    CHECK(E == E.transpose());
  }
  CHECK(exp_symmetric(Eigen::Matrix3d::Zero()) == Eigen::Matrix3d::Identity());
  // A float-noise stretch (single-precision bone matrices): I + L + L^2/2 to the last bit's order.
  const Eigen::Matrix3d L = spd(3e-8, -1e-7, 5e-8, frame);
  CHECK(max_diff(exp_symmetric(L), Eigen::Matrix3d(Eigen::Matrix3d::Identity() + L + 0.5 * L * L)) <= 4.5e-16);
}

TEST_CASE("bone_stretches: a rigid pose has none, and its rotations keep their bits") {
  TubeRig r;
  const std::vector<Eigen::Quaterniond> q = {about(Eigen::Vector3d(0.2, 1, 0), 50), about(Eigen::Vector3d(1, 0, 0), 80),
                                             about(Eigen::Vector3d(0, 1, 1), -30)};
  const BoneTransforms T = forward_kinematics(r.t.skel, q);
  CHECK(bone_stretches(T).rigid());
  const auto rot = bone_rotations(T);
  for (size_t b = 0; b < T.size(); ++b)
    CHECK(rot[b].coeffs() == Eigen::Quaterniond(T[b].linear()).normalized().coeffs());
}

TEST_CASE("forward kinematics with local translation and scale") {
  TubeRig r;
  const Skeleton& s = r.t.skel;
  const std::vector<Eigen::Quaterniond> q = {about(Eigen::Vector3d(0.2, 1, 0), 50), about(Eigen::Vector3d(1, 0, 0), 80),
                                             about(Eigen::Vector3d(0, 1, 1), -30)};
  // No translation and unit scales: the rotation-only FK to the bit (empty or explicit).
  const BoneTransforms T0 = forward_kinematics(s, q, Eigen::Vector3d(0.1, 0.2, 0.3));
  for (const BoneLocalTRS& l : {BoneLocalTRS{}, no_local(3)}) {
    const BoneTransforms T1 = forward_kinematics(s, q, l, Eigen::Vector3d(0.1, 0.2, 0.3));
    for (int b = 0; b < 3; ++b) CHECK(T1[b].matrix() == T0[b].matrix());
  }
  // A root bone's local translation moves every bone by it (the parent of a root is the world).
  BoneLocalTRS l = no_local(3);
  const Eigen::Vector3d t(0.5, -1, 2);
  l.translations.row(0) = t.transpose();
  const BoneTransforms Tt = forward_kinematics(s, q, l);
  const BoneTransforms Tr = forward_kinematics(s, q);
  for (int b = 0; b < 3; ++b) CHECK(max_diff((Tt[b] * Tr[b].inverse()).matrix(), Eigen::Affine3d(Eigen::Translation3d(t)).matrix()) < 1e-14);
  // A child's local translation is in its parent's frame: bone 1 moved by R_0 t.
  l = no_local(3);
  l.translations.row(1) = t.transpose();
  const BoneTransforms Tc = forward_kinematics(s, q, l);
  CHECK(max_diff(Tc[1].translation() - Tr[1].translation(), Tr[0].linear() * t) < 1e-14);
  // A per-axis root scale about the root joint (0, 0, 0), children attached at the scaled tips.
  l = no_local(3);
  l.scales.row(0) << 2, 0.5, 3;
  const BoneTransforms Ts = forward_kinematics(s, r.id, l);
  for (int b = 0; b < 3; ++b) CHECK(max_diff(Ts[b].matrix(), Eigen::Affine3d(Eigen::Scaling(2.0, 0.5, 3.0)).matrix()) < 1e-15);
  const Eigen::MatrixXd P = posed_bone_endpoints(s, Ts);
  CHECK(max_diff(P.row(2), P.row(1)) == 0);  // bone 1 starts where bone 0 ends
  CHECK(max_diff(P.row(5), Eigen::RowVector3d(0, 0, 9)) < 1e-14);
  CHECK(max_diff(bone_pivots(s), s.joints.topRows(3)) == 0);
}

TEST_CASE("lbs and dqs reproduce a root translation and a 2x joint scale of a bone that holds every weight exactly") {
  TubeRig r;
  const Eigen::MatrixXd& V = r.t.mesh.V;
  SparseWeights all_on_1;
  for (long i = 0; i < V.rows(); ++i) {
    all_on_1.bone.push_back(1);
    all_on_1.weight.push_back(1.0);
    all_on_1.offset.push_back(static_cast<int>(i) + 1);
  }
  BoneLocalTRS l = no_local(3);
  l.scales.row(1).setConstant(2.0);
  l.translations.row(0) << 0.25, -1.5, 3;
  const std::vector<Eigen::Quaterniond> q = {about(Eigen::Vector3d(0, 1, 0), 35), about(Eigen::Vector3d(1, 0, 0), 60),
                                             Eigen::Quaterniond::Identity()};
  const BoneTransforms T = forward_kinematics(r.t.skel, q, l);
  // Closed form: x -> t + R_0 (s_1 + R_1 2 (x - s_1)) with s_1 = (0, 0, 1), the root joint at 0.
  const Eigen::Vector3d s1(0, 0, 1);
  Eigen::MatrixXd expect(V.rows(), 3);
  for (long i = 0; i < V.rows(); ++i)
    expect.row(i) = (l.translations.row(0).transpose() +
                     q[0] * (s1 + q[1] * (2.0 * (Eigen::Vector3d(V.row(i)) - s1)))).transpose();
  CHECK(max_diff(linear_blend_skinning(V, all_on_1, T), expect) < 1e-13);
  const Eigen::MatrixXd pivots = bone_pivots(r.t.skel);
  CHECK(max_diff(dual_quaternion_skinning(V, all_on_1, T, &pivots), expect) < 1e-13);
  CHECK(max_diff(dual_quaternion_skinning(V, all_on_1, T), expect) < 1e-13);  // any pivot, one bone
}

TEST_CASE("dqs with scale: two phases, scale blended linearly about the pivots, then the rigid parts") {
  TubeRig r;
  const Eigen::MatrixXd& V = r.t.mesh.V;
  // A uniform scale of the whole skeleton at the root joint with a rotation of the root: every bone
  // has the same transform, so any weights reproduce it.
  BoneLocalTRS l = no_local(3);
  l.scales.row(0) << 1.5, 0.5, 2;
  const std::vector<Eigen::Quaterniond> q = {about(Eigen::Vector3d(1, 1, 0), 70), Eigen::Quaterniond::Identity(),
                                             Eigen::Quaterniond::Identity()};
  const BoneTransforms T = forward_kinematics(r.t.skel, q, l);
  const SkeletalDeformer d(r.t.mesh, r.t.skel, r.t.handles);
  const Eigen::MatrixXd expect = ((V * T[0].linear().transpose()).rowwise() + T[0].translation().transpose());
  CHECK(max_diff(d.dual_quaternion(T), expect) < 1e-12);
  CHECK(max_diff(d.linear_blend(T), expect) < 1e-12);
}

TEST_CASE("poisson follows a root translation rigidly and a uniform skeleton scale exactly, both pin modes") {
  TubeRig r;
  const Eigen::MatrixXd& V = r.t.mesh.V;
  const std::vector<Eigen::Quaterniond> q = {about(Eigen::Vector3d(0.3, -0.5, 0.8), 117), Eigen::Quaterniond::Identity(),
                                             Eigen::Quaterniond::Identity()};
  for (PinMode mode : {PinMode::kTranslation, PinMode::kRootHandle}) {
    SkinningOptions o;
    o.pin = mode;
    const SkeletalDeformer d(r.t.mesh, r.t.skel, r.t.handles, o);
    // Root translation (a local translation of the root bone): a rigid motion of the whole mesh.
    BoneLocalTRS l = no_local(3);
    l.translations.row(0) << 2, -3, 0.5;
    const BoneTransforms T = forward_kinematics(r.t.skel, q, l);
    const Eigen::MatrixXd rigid = ((V * q[0].toRotationMatrix().transpose()).rowwise() + l.translations.row(0));
    CHECK(max_diff(d.pose(T), rigid) < 1e-10);
    // A uniform scale 1.7 of the root (children inherit it) scales the mesh about the root joint.
    l.scales.row(0).setConstant(1.7);
    const BoneTransforms Ts = forward_kinematics(r.t.skel, q, l);
    const Eigen::MatrixXd scaled = ((1.7 * V * q[0].toRotationMatrix().transpose()).rowwise() + l.translations.row(0));
    CHECK(max_diff(d.pose(Ts), scaled) < 1e-10);
    // Rigid poses: the per-face transforms are the rotations, to the bit.
    const BoneTransforms Tr = forward_kinematics(r.t.skel, q);
    const auto M = d.face_transforms(Tr), R = d.face_rotations(Tr);
    for (size_t f = 0; f < M.size(); ++f) REQUIRE(M[f] == R[f]);
  }
}

TEST_CASE("poisson with a scaled bone: faces of that bone alone stretch by its S, blended faces by the log mean") {
  TubeRig r;
  const SkeletalDeformer d(r.t.mesh, r.t.skel, r.t.handles);
  BoneLocalTRS l = no_local(3);
  l.scales.row(2) << 1, 1, 2;  // the last bone stretched along its axis
  const BoneTransforms T = forward_kinematics(r.t.skel, r.id, l);
  const auto M = d.face_transforms(T);
  const SparseWeights& w = d.face_weights();
  int single = 0, blended = 0;
  for (int f = 0; f < w.rows(); ++f) {
    double lz = 0, total = 0;
    for (int e = w.offset[f]; e < w.offset[f + 1]; ++e) {
      lz += w.weight[e] * (w.bone[e] == 2 ? std::log(2.0) : 0.0);
      total += w.weight[e];
    }
    const Eigen::Matrix3d expect = Eigen::Vector3d(1, 1, std::exp(lz / total)).asDiagonal();
    REQUIRE(max_diff(M[f], expect) < 1e-12);
    (w.count(f) == 1 ? single : blended)++;
  }
  CHECK(single > 0);
  CHECK(blended > 0);
  // The stitched tube lengthens, by less than bone 2's doubled length (a stretch of at most 2 over
  // the faces it reaches, up to 1 along z past z = 2) and stays straight (x, y as at rest).
  const Eigen::MatrixXd X = d.pose(T);
  CHECK(X.col(2).maxCoeff() > 3.5);
  CHECK(X.col(2).maxCoeff() < 4.0);
  CHECK(max_diff(X.leftCols(2), r.t.mesh.V.leftCols(2)) < 1e-9);
}
