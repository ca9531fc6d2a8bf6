#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/skeleton.hpp"

using namespace deform;

namespace {
// A chain along z: joints 0 (0,0,0) -> 1 (0,0,1) -> 2 (0,0,2) -> 3 (0,0,3), bones listed out of
// order so that the parent derivation cannot lean on file order.
Skeleton chain() {
  Eigen::MatrixXd J(4, 3);
  J << 0, 0, 0, 0, 0, 1, 0, 0, 2, 0, 0, 3;
  Eigen::MatrixXi B(3, 2);
  B << 2, 3, 0, 1, 1, 2;
  return make_skeleton(J, B);
}
Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()));
}
}  // namespace

TEST_CASE("bone parents come from shared joints, in any file order") {
  const Skeleton s = chain();
  REQUIRE(s.bone_parent(0) == 2);
  REQUIRE(s.bone_parent(1) == -1);
  REQUIRE(s.bone_parent(2) == 1);
  REQUIRE(s.order(0) == 1);
  REQUIRE(s.order(1) == 2);
  REQUIRE(s.order(2) == 0);
  Eigen::MatrixXd J(3, 3);
  J.setZero();
  Eigen::MatrixXi bad(2, 2);
  bad << 0, 1, 2, 1;
  CHECK_THROWS_WITH(make_skeleton(J, bad, "s.tgf"), Catch::Contains("s.tgf") && Catch::Contains("both end at joint 1"));
  bad << 0, 1, 1, 3;
  CHECK_THROWS_WITH(make_skeleton(J, bad), Catch::Contains("names joint 3"));
  bad << 1, 2, 2, 1;
  CHECK_THROWS_WITH(make_skeleton(J, bad), Catch::Contains("cycle"));
}

TEST_CASE("forward kinematics composes relative rotations about each bone's source joint") {
  const Skeleton s = chain();
  // Bend the root bone 90 deg about x at joint 0, and the middle bone another 90 deg about x at
  // joint 1. Expected by hand: joint 1 -> (0,-1,0); joint 2 -> (0,-1,-1); joint 3 -> (0,-1,-2).
  std::vector<Eigen::Quaterniond> q(3, Eigen::Quaterniond::Identity());
  q[1] = about(Eigen::Vector3d::UnitX(), 90);
  q[2] = about(Eigen::Vector3d::UnitX(), 90);
  const BoneTransforms T = forward_kinematics(s, q, Eigen::Vector3d(0.5, 0, 0));
  const Eigen::MatrixXd P = posed_bone_endpoints(s, T);
  const Eigen::Vector3d t(0.5, 0, 0);
  REQUIRE((P.row(2).transpose() - (t + Eigen::Vector3d(0, 0, 0))).norm() < 1e-15);   // bone 1 source
  REQUIRE((P.row(3).transpose() - (t + Eigen::Vector3d(0, -1, 0))).norm() < 1e-15);  // bone 1 target
  REQUIRE((P.row(5).transpose() - (t + Eigen::Vector3d(0, -1, -1))).norm() < 1e-15); // bone 2 target
  REQUIRE((P.row(1).transpose() - (t + Eigen::Vector3d(0, -1, -2))).norm() < 1e-15); // bone 0 target
  // connectivity: each child's source lands on its parent's target
  REQUIRE((P.row(4) - P.row(3)).norm() < 1e-15);
  REQUIRE((P.row(0) - P.row(5)).norm() < 1e-15);
  CHECK_THROWS_WITH(forward_kinematics(s, std::vector<Eigen::Quaterniond>(2)),
                    Catch::Contains("2 rotations") && Catch::Contains("3 bones"));
}

TEST_CASE("quaternion pose frames are validated: counts, zero quaternions, normalisation") {
  Eigen::MatrixXd Q(6, 4);
  Q << 0, 0, 0, 1, 0, 0, 0, 2, 0, 0.6, 0, 0.8,  // frame 0: bone 1 not unit
      0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1;       // frame 1: bone 1 zero
  REQUIRE(pose_frame_count(Q, 3) == 2);
  std::vector<int> warn;
  const auto q = pose_frame(Q, 3, 0, &warn);
  REQUIRE(warn == std::vector<int>{1});
  REQUIRE(q[1].w() == 1.0);
  REQUIRE(std::abs(q[2].y() - 0.6) < 1e-15);  // [x y z w] order
  CHECK_THROWS_WITH(pose_frame(Q, 3, 1, nullptr, "pose.dmat"),
                    Catch::Contains("pose.dmat") && Catch::Contains("zero quaternion") && Catch::Contains("bone 1"));
  CHECK_THROWS_WITH(pose_frame_count(Q, 4), Catch::Contains("6 rotations") && Catch::Contains("4 bones"));
  CHECK_THROWS_WITH(pose_frame(Q, 3, 2), Catch::Contains("2 frames"));
  CHECK_THROWS_AS(pose_frame_count(Eigen::MatrixXd::Zero(3, 3), 3), InputError);
}

TEST_CASE("rotation-vector keys interpolate unwrapped: 0 to 360 degrees passes through 180") {
  RotationKey a, b;
  a.frame = 1;
  a.rotvec = Eigen::MatrixXd::Zero(1, 3);
  b.frame = 11;
  b.rotvec = Eigen::MatrixXd(1, 3);
  b.rotvec << 0, 0, 2 * M_PI;
  const Eigen::MatrixXd mid = interpolate_rotation_keys({a, b}, 6);
  REQUIRE(std::abs(mid(0, 2) - M_PI) < 1e-15);
  const Eigen::Quaterniond q = quaternion_from_rotation_vector(mid.row(0).transpose());
  // 180 deg about z maps x to -x
  REQUIRE((q * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitX()).norm() < 1e-15);
  // a quarter of the way: 90 deg
  const Eigen::Quaterniond q4 = quaternion_from_rotation_vector(interpolate_rotation_keys({a, b}, 3.5).row(0).transpose());
  REQUIRE((q4 * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-15);
  // the full turn is the identity rotation
  const Eigen::Quaterniond qe = quaternion_from_rotation_vector(b.rotvec.row(0).transpose());
  REQUIRE((qe * Eigen::Vector3d(1, 2, 3) - Eigen::Vector3d(1, 2, 3)).norm() < 1e-14);
  // clamped outside the keys
  REQUIRE(interpolate_rotation_keys({a, b}, 20)(0, 2) == 2 * M_PI);
  REQUIRE(interpolate_rotation_keys({a, b}, -3)(0, 2) == 0);
  CHECK_THROWS_WITH(interpolate_rotation_keys({b, a}, 3), Catch::Contains("does not come after"));
  // log/exp round trip near pi
  const Eigen::Vector3d r(0.3, -1.2, 2.5);
  REQUIRE((rotation_vector_from_quaternion(quaternion_from_rotation_vector(r)) - r).norm() < 1e-14);
}
