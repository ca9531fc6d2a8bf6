#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mesh/bounding_box.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/tgf_io.hpp"
#include "skinning/deformation_quality.hpp"
#include "skinning/handles.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/skeletal_deformer.hpp"

using namespace deform;

namespace {
const std::string kData = std::string(DEFORM_DATA) + "/skinning/";

struct Set {
  TriMesh mesh;
  Skeleton skel;
  Eigen::VectorXi handles;
};
Set load(const std::string& name) {
  Set s;
  const std::string dir = kData + name + "/";
  s.mesh = read_mesh(dir + "rest.obj");
  s.skel = make_skeleton(read_tgf(dir + "skeleton.tgf"), dir + "skeleton.tgf");
  s.handles = handles_from_values(read_dmat(dir + "handles.dmat"), static_cast<int>(s.mesh.V.rows()),
                                  s.skel.bone_count(), dir + "handles.dmat");
  return s;
}
double diag(const Eigen::MatrixXd& V) { return bounding_box_diagonal(V); }
// These tests were written against the thesis's pins (the root handle held rigidly), which the
// rig's options no longer default to (a job's default is translation).
const SkinningOptions kRootHandlePins{0.95, PinMode::kRootHandle, -1};
double mean_dist(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) { return (A - B).rowwise().norm().mean(); }
}  // namespace

TEST_CASE("human: fields are a partition of unity, bones without handles are reported") {
  const Set s = load("context-aware");
  REQUIRE(s.mesh.V.rows() == 18453);
  REQUIRE(s.skel.bone_count() == 28);
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, kRootHandlePins);
  // handles.dmat holds no vertex of bones 1, 2, 12, 13 (counted from the file)
  REQUIRE(d.fields().bones_without_handle == std::vector<int>{1, 2, 12, 13});
  REQUIRE((d.fields().W.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-10);
  WARN("human field range [" << d.fields().min_value << ", " << d.fields().max_value << "]");
  REQUIRE(d.fields().min_value > -1e-3);
  REQUIRE(d.fields().max_value < 1 + 1e-3);
  REQUIRE(d.root_bone() == 0);
  // every face keeps at least one weight and rows sum to 1 after truncation
  const Eigen::MatrixXd H = d.face_weights().dense(28);
  REQUIRE((H.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
}

TEST_CASE("human: the FK convention poses the rest mesh onto the given examples") {
  // Oracle: the data set's examples egN.obj are the rest mesh in pose egN.dmat plus small context
  // changes. LBS with the right convention lands close; the conjugated quaternions (rotations read
  // in the opposite sense) land far, which tells the conventions apart by numbers.
  const Set s = load("context-aware");
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, kRootHandlePins);
  const double dg = diag(s.mesh.V);
  for (int e = 0; e < 4; ++e) {
    const TriMesh ex = read_mesh(kData + "context-aware/eg" + std::to_string(e) + ".obj");
    const Eigen::MatrixXd Q = read_dmat(kData + "context-aware/eg" + std::to_string(e) + ".dmat");
    std::vector<Eigen::Quaterniond> q = pose_frame(Q, 28, 0);
    const BoneTransforms T = forward_kinematics(s.skel, q);
    for (auto& x : q) x = x.conjugate();
    const BoneTransforms Tw = forward_kinematics(s.skel, q);
    const double right = mean_dist(d.linear_blend(T), ex.V) / dg, wrong = mean_dist(d.linear_blend(Tw), ex.V) / dg;
    PoissonStats st;
    const double poisson = mean_dist(d.pose(T, &st), ex.V) / dg;
    WARN("example " << e << ": mean distance / diagonal: lbs " << right << " poisson " << poisson
                    << " (conjugated lbs " << wrong << ", rest " << mean_dist(s.mesh.V, ex.V) / dg << ")");
    REQUIRE(right < 0.02);
    REQUIRE(poisson < 0.02);
    REQUIRE(wrong > 3 * right);
    REQUIRE(st.relative_residual < 1e-10);
  }
}

TEST_CASE("human: all 394 frames of pose.dmat run with small residuals and no collapse") {
  const Set s = load("context-aware");
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, kRootHandlePins);
  const Eigen::MatrixXd Q = read_dmat(kData + "context-aware/pose.dmat");
  const int frames = pose_frame_count(Q, 28);
  REQUIRE(frames == 394);
  double worst_residual = 0, worst_edge = 1e300, worst_joint_gap = 0;
  for (int f = 0; f < frames; ++f) {
    const BoneTransforms T = forward_kinematics(s.skel, pose_frame(Q, 28, f));
    // joint connectivity: a child's posed source joint is its parent's posed target joint
    const Eigen::MatrixXd P = posed_bone_endpoints(s.skel, T);
    for (int b = 0; b < 28; ++b)
      if (s.skel.bone_parent(b) >= 0)
        worst_joint_gap = std::max(worst_joint_gap, (P.row(2 * b) - P.row(2 * s.skel.bone_parent(b) + 1)).norm());
    PoissonStats st;
    const Eigen::MatrixXd X = d.pose(T, &st);
    REQUIRE(X.allFinite());
    worst_residual = std::max(worst_residual, st.relative_residual);
    worst_edge = std::min(worst_edge, min_edge_length_ratio(s.mesh.V, X, s.mesh.F));
  }
  WARN("394 frames: worst residual " << worst_residual << ", smallest edge ratio " << worst_edge);
  REQUIRE(worst_joint_gap < 1e-12);
  REQUIRE(worst_residual < 1e-10);
  REQUIRE(worst_edge > 0.2);
}

TEST_CASE("hand: the target pose keeps bone lengths and the skin close to LBS") {
  const Set s = load("hand");
  REQUIRE(s.skel.bone_count() == 20);
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, kRootHandlePins);
  const Eigen::MatrixXd Q = read_dmat(kData + "hand/pose_target.dmat");
  const BoneTransforms T = forward_kinematics(s.skel, pose_frame(Q, 20, 0));
  const Eigen::MatrixXd P = posed_bone_endpoints(s.skel, T);
  for (int b = 0; b < 20; ++b) {
    const double rest = (s.skel.joints.row(s.skel.bones(b, 0)) - s.skel.joints.row(s.skel.bones(b, 1))).norm();
    REQUIRE(std::abs((P.row(2 * b) - P.row(2 * b + 1)).norm() - rest) < 1e-12);
    if (s.skel.bone_parent(b) >= 0) REQUIRE((P.row(2 * b) - P.row(2 * s.skel.bone_parent(b) + 1)).norm() < 1e-12);
  }
  PoissonStats st;
  const Eigen::MatrixXd X = d.pose(T, &st), B = d.linear_blend(T), Dq = d.dual_quaternion(T);
  const double dg = diag(s.mesh.V);
  WARN("hand target: poisson-lbs " << mean_dist(X, B) / dg << " dqs-lbs " << mean_dist(Dq, B) / dg
                                   << " rest-lbs " << mean_dist(s.mesh.V, B) / dg << " residual " << st.relative_residual);
  // the pose moves the skin a lot; Poisson and the baselines agree far better than rest vs posed
  REQUIRE(mean_dist(X, B) < 0.25 * mean_dist(s.mesh.V, B));
  REQUIRE(diag(X) < 1.5 * dg);  // no explosion
  REQUIRE(st.relative_residual < 1e-10);
  const Eigen::MatrixXd seq = read_dmat(kData + "hand/pose.dmat");
  REQUIRE(pose_frame_count(seq, 20) == 34);
  double worst_edge = 1e300;
  for (int f = 0; f < 34; ++f) {
    PoissonStats fs;
    const Eigen::MatrixXd Y = d.pose(forward_kinematics(s.skel, pose_frame(seq, 20, f)), &fs);
    REQUIRE(fs.relative_residual < 1e-10);
    worst_edge = std::min(worst_edge, min_edge_length_ratio(s.mesh.V, Y, s.mesh.F));
  }
  WARN("hand 34 frames: smallest edge ratio " << worst_edge);
  REQUIRE(worst_edge > 0.1);
}

TEST_CASE("real-data input errors name the counts") {
  const Set s = load("hand");
  const Eigen::MatrixXd Q = read_dmat(kData + "context-aware/pose.dmat");  // a 28-bone pose
  CHECK_THROWS_WITH(pose_frame(Q, 20, 0, nullptr, "pose.dmat"), Catch::Contains("20 bones"));
  CHECK_THROWS_WITH(handles_from_values(read_dmat(kData + "hand/handles.dmat"), 18453, 20, "handles.dmat"),
                    Catch::Contains("18453 vertices"));
}

TEST_CASE("cylinder: a 360-degree twist given as a rotation vector turns the middle by about 180") {
  const Set s = load("cylinder");
  REQUIRE(s.skel.bone_count() == 2);
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, SkinningOptions{1.0, PinMode::kRootHandle, -1});
  const Eigen::Vector3d axis =
      (s.skel.joints.row(s.skel.bones(1, 1)) - s.skel.joints.row(s.skel.bones(1, 0))).transpose().normalized();
  Eigen::MatrixXd rv = Eigen::MatrixXd::Zero(2, 3);
  rv.row(1) = 2 * M_PI * axis.transpose();
  const auto hints = unwrapped_rotation_vectors(s.skel, rv);
  const BoneTransforms T = forward_kinematics(s.skel, quaternions_from_rotation_vectors(rv));
  const auto R = d.face_rotations(T, &hints);
  const auto R0 = d.face_rotations(T);
  // Oracle: a face with weights (h, 1-h) between bone 0 (identity) and bone 1 (a full turn) rotates
  // by (1-h) * 360 degrees about the axis when unwrapped, and not at all without the hints.
  const Eigen::MatrixXd H = face_averages(s.mesh.F, d.fields().W);
  int checked = 0;
  for (int f = 0; f < s.mesh.F.rows(); ++f) {
    const double turn = 2 * M_PI * H(f, 1);
    const Eigen::Matrix3d expect = Eigen::AngleAxisd(turn, axis).toRotationMatrix();
    REQUIRE((R[f] - expect).norm() < 1e-9);
    REQUIRE((R0[f] - Eigen::Matrix3d::Identity()).norm() < 1e-9);
    if (H(f, 1) > 0.4 && H(f, 1) < 0.6) ++checked;
  }
  REQUIRE(checked > 10);  // faces near a half turn exist
  PoissonStats st;
  const Eigen::MatrixXd X = d.pose(T, &st, &hints);
  REQUIRE(X.allFinite());
  REQUIRE(st.relative_residual < 1e-10);
  WARN("cylinder 360 twist: volume ratio " << signed_volume(X, s.mesh.F) / signed_volume(s.mesh.V, s.mesh.F)
                                           << ", min edge ratio " << min_edge_length_ratio(s.mesh.V, X, s.mesh.F));
}

TEST_CASE("posing is bitwise identical for any thread count") {
  const Set s = load("hand");
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, kRootHandlePins);
  const BoneTransforms T = forward_kinematics(s.skel, pose_frame(read_dmat(kData + "hand/pose_target.dmat"), 20, 0));
  set_thread_count(1);
  const Eigen::MatrixXd a = d.pose(T), la = d.linear_blend(T), qa = d.dual_quaternion(T);
  set_thread_count(3);
  const Eigen::MatrixXd b = d.pose(T), lb = d.linear_blend(T), qb = d.dual_quaternion(T);
  set_thread_count(0);
  REQUIRE((a.array() == b.array()).all());
  REQUIRE((la.array() == lb.array()).all());
  REQUIRE((qa.array() == qb.array()).all());
}

TEST_CASE("a rig built from cached fields poses exactly like the solved one") {
  const Set s = load("hand");
  const SkeletalDeformer d(s.mesh, s.skel, s.handles, kRootHandlePins);
  const SkeletalDeformer c(s.mesh, s.skel, s.handles, d.fields().W, kRootHandlePins);
  const BoneTransforms T = forward_kinematics(s.skel, pose_frame(read_dmat(kData + "hand/pose_target.dmat"), 20, 0));
  REQUIRE((d.pose(T).array() == c.pose(T).array()).all());
  REQUIRE(c.fields().bones_without_handle == d.fields().bones_without_handle);
  CHECK_THROWS_WITH(SkeletalDeformer(s.mesh, s.skel, s.handles, Eigen::MatrixXd::Zero(3, 20), kRootHandlePins),
                    Catch::Contains("3 by 20") && Catch::Contains("4780 by 20"));
}
