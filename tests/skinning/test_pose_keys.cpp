// Skeletal keys with interpolation modes, translations and scales (interpolate_pose_keys): linear
// as before to the bit, step holds, smooth passes through the keys and is C1, scales in log space.
#include <catch2/catch.hpp>
#include <cmath>

#include "skinning/rotation_keys.hpp"

using namespace deform;

namespace {
RotationKey key(double frame, double angle_deg, KeyInterpolation mode = KeyInterpolation::kLinear) {
  RotationKey k;
  k.frame = frame;
  k.rotvec = Eigen::MatrixXd::Zero(2, 3);
  k.rotvec(1, 2) = angle_deg * M_PI / 180;  // bone 1 about z
  k.rotvec(0, 0) = 0.1 * frame;             // bone 0 about x, not linear in the frame
  k.rotvec(0, 0) *= k.rotvec(0, 0);
  k.interpolation = mode;
  return k;
}
std::vector<RotationKey> keys(KeyInterpolation mode) {
  return {key(1, 0, mode), key(5, 90, mode), key(9, 360, mode), key(15, 400, mode), key(20, -30, mode)};
}
}  // namespace

TEST_CASE("linear pose keys give interpolate_rotation_keys's rotation vectors to the bit") {
  const auto k = keys(KeyInterpolation::kLinear);
  for (double f = -2; f <= 23; f += 0.25) {
    const KeyedPose p = interpolate_pose_keys(k, f);
    REQUIRE(p.rotvec == interpolate_rotation_keys(k, f));
    CHECK(p.translation.size() == 0);
    CHECK(p.scale.size() == 0);
  }
}

TEST_CASE("step keys hold each key's values until the next key's frame") {
  const auto k = keys(KeyInterpolation::kStep);
  for (size_t i = 0; i + 1 < k.size(); ++i)
    for (double f = k[i].frame; f < k[i + 1].frame; f += 0.5) REQUIRE(interpolate_pose_keys(k, f).rotvec == k[i].rotvec);
  CHECK(interpolate_pose_keys(k, 20).rotvec == k.back().rotvec);
  CHECK(interpolate_pose_keys(k, 30).rotvec == k.back().rotvec);
}

TEST_CASE("smooth keys pass through the keys, are C1 (finite differences) and stay unwrapped") {
  const auto k = keys(KeyInterpolation::kSmooth);
  for (const RotationKey& kk : k) CHECK((interpolate_pose_keys(k, kk.frame).rotvec - kk.rotvec).cwiseAbs().maxCoeff() < 1e-14);
  // One-sided slopes at every interior key agree (C1); at a midpoint the central difference has
  // no jump either.
  const double h = 1e-5;
  for (size_t i = 1; i + 1 < k.size(); ++i) {
    const double f = k[i].frame;
    const Eigen::MatrixXd v = interpolate_pose_keys(k, f).rotvec;
    const Eigen::MatrixXd left = (v - interpolate_pose_keys(k, f - h).rotvec) / h;
    const Eigen::MatrixXd right = (interpolate_pose_keys(k, f + h).rotvec - v) / h;
    INFO("key " << i);
    CHECK((left - right).cwiseAbs().maxCoeff() < 1e-3 * (1 + right.cwiseAbs().maxCoeff()));
    // The Catmull-Rom tangent: (v_{i+1} - v_{i-1}) / (f_{i+1} - f_{i-1}).
    const Eigen::MatrixXd m = (k[i + 1].rotvec - k[i - 1].rotvec) / (k[i + 1].frame - k[i - 1].frame);
    CHECK((right - m).cwiseAbs().maxCoeff() < 1e-3 * (1 + m.cwiseAbs().maxCoeff()));
  }
  // Unwrapped: evenly spaced keys 0, 360, 720 degrees are a linear ramp, which Catmull-Rom
  // reproduces, so the frame between two keys is at 180 and 540 degrees (not a shortest path).
  const std::vector<RotationKey> turn = {key(0, 0, KeyInterpolation::kSmooth), key(4, 360, KeyInterpolation::kSmooth),
                                         key(8, 720, KeyInterpolation::kSmooth)};
  CHECK(interpolate_pose_keys(turn, 2).rotvec(1, 2) == Approx(M_PI).epsilon(1e-12));
  CHECK(interpolate_pose_keys(turn, 6).rotvec(1, 2) == Approx(3 * M_PI).epsilon(1e-12));
}

TEST_CASE("a key's own mode governs the segment leaving it") {
  auto k = keys(KeyInterpolation::kLinear);
  k[1].interpolation = KeyInterpolation::kStep;  // 5 -> 9 held, the others linear
  CHECK(interpolate_pose_keys(k, 7).rotvec == k[1].rotvec);
  CHECK(interpolate_pose_keys(k, 3).rotvec == interpolate_rotation_keys(k, 3));
  CHECK(interpolate_pose_keys(k, 12).rotvec == interpolate_rotation_keys(k, 12));
}

TEST_CASE("translations interpolate like rotation vectors, scales in log space") {
  std::vector<RotationKey> k = {key(0, 0), key(10, 90)};
  k[0].translation = Eigen::MatrixXd::Zero(2, 3);
  k[1].translation = Eigen::MatrixXd::Constant(2, 3, 4.0);
  k[0].scale = Eigen::MatrixXd::Ones(2, 3);
  k[1].scale = Eigen::MatrixXd::Constant(2, 3, 4.0);
  k[1].scale(1, 0) = 2.0;
  const KeyedPose half = interpolate_pose_keys(k, 5);
  CHECK((half.translation.array() - 2.0).abs().maxCoeff() < 1e-15);
  CHECK(half.scale(0, 0) == Approx(2.0).epsilon(1e-14));           // sqrt(1 * 4), the geometric mean
  CHECK(half.scale(1, 0) == Approx(std::sqrt(2.0)).epsilon(1e-14));
  CHECK(interpolate_pose_keys(k, 10).scale == k[1].scale);  // on a key: the key's own scales
  CHECK(interpolate_pose_keys(k, 0).scale == k[0].scale);
  for (RotationKey& kk : k) kk.interpolation = KeyInterpolation::kStep;
  CHECK(interpolate_pose_keys(k, 9.5).scale == k[0].scale);
  CHECK(interpolate_pose_keys(k, 9.5).translation == k[0].translation);
}
