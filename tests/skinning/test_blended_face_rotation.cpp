#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "core/parallel.hpp"
#include "skinning/blended_face_rotation.hpp"
#include "skinning/rotation_blend.hpp"
#include "skinning/rotation_keys.hpp"

using namespace deform;

namespace {
bool same_bits(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return std::memcmp(A.data(), B.data(), sizeof(double) * 9) == 0; }

Eigen::Quaterniond random_rotation(std::mt19937_64& g) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(g), n(g), n(g), n(g)).normalized();
}

// A face's (sum, total) of every kind the blend meets and the pair's fallbacks: ordinary logs up to
// a few turns (unwrapped branches), float-noise logs, zero, below quaternion_from_rotation_vector's
// 1e-300 identity, subnormal, near overflow, infinite and NaN sums (the one-face route's output, whatever
// it is, must come out of the pair too), a zero total and untruncated totals off 1 by rounding.
struct FaceSum {
  Eigen::Vector3d sum;
  double total;
};
FaceSum random_face_sum(std::mt19937_64& g) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d dir(u(g), u(g), u(g));
  const int kind = static_cast<int>(g() % 14);
  const double scales[] = {1.0, 3.0, 12.0, 1e-7, 1e-13, 0.0, 1e-301, 1e-310, 1e300, 1.0, 0.3, 5.0, 1.0, 1.0};
  FaceSum s{dir * scales[kind], 1.0};
  if (kind == 9) s.sum.z() = 0;  // an exact zero component
  if (kind == 12) s.sum.y() = std::numeric_limits<double>::infinity();
  if (kind == 13) s.sum.x() = std::numeric_limits<double>::quiet_NaN();
  const int t = static_cast<int>(g() % 4);
  if (t == 1) s.total = 0;
  if (t == 2) s.total = 1 - 1e-16 * (1 + u(g));
  if (t == 3) s.total = 0.75 + 0.5 * (u(g) + 1);
  return s;
}
}  // namespace

TEST_CASE("the two-face blend exponential gives blended_face_rotation's bits in both lanes") {
  std::mt19937_64 g(7);
  long compared = 0;
  for (int i = 0; i < 28000; ++i) {
    const Eigen::Quaterniond a = random_rotation(g), b = random_rotation(g);
    const FaceSum s0 = random_face_sum(g), s1 = random_face_sum(g);
    Eigen::Matrix3d R0, R1;
    blended_face_rotation_pair(a, s0.sum, s0.total, b, s1.sum, s1.total, R0, R1);
    const Eigen::Matrix3d E0 = blended_face_rotation(a, s0.sum, s0.total), E1 = blended_face_rotation(b, s1.sum, s1.total);
    INFO("pair " << i << ": sums " << s0.sum.transpose() << " / " << s0.total << " and " << s1.sum.transpose() << " / "
                 << s1.total);
    REQUIRE(same_bits(R0, E0));
    REQUIRE(same_bits(R1, E1));
    compared += 2;
  }
  CHECK(compared == 56000);
}

TEST_CASE("blended_face_rotation is R_1 exp(s / total): closed forms") {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d axis = Eigen::Vector3d(-2, 1, 0.5).normalized();
  // s / total = 0.9 about `axis`; the pair must agree with the closed form too, not only with the one-face route
  const Eigen::Matrix3d expect = (a * Eigen::Quaterniond(Eigen::AngleAxisd(0.9, axis))).toRotationMatrix();
  Eigen::Matrix3d R0, R1;
  blended_face_rotation_pair(a, 1.8 * axis, 2.0, a, 0.9 * axis, 0.0, R0, R1);
  CHECK((R0 - expect).norm() < 1e-15);
  CHECK((R1 - expect).norm() < 1e-15);  // a zero total leaves the sum undivided
  CHECK((blended_face_rotation(a, Eigen::Vector3d::Zero(), 1.0) - a.toRotationMatrix()).norm() < 1e-15);
  // a full turn about any axis is the identity rotation (q = -1)
  blended_face_rotation_pair(a, 2 * M_PI * axis, 1.0, a, Eigen::Vector3d(0, 0, 4 * M_PI), 1.0, R0, R1);
  CHECK((R0 - a.toRotationMatrix()).norm() < 1e-14);
  CHECK((R1 - a.toRotationMatrix()).norm() < 1e-14);
}

TEST_CASE("blend_rotations pairs its blended faces without changing a bit, for any thread count") {
  // Faces of 1 to 5 bones in an irregular order, more than one parallel chunk (2048 faces), so that
  // pairs form across single-bone faces and a chunk can end with a face held for a partner.
  std::mt19937_64 g(11);
  const int nb = 9, nf = 5001;
  std::vector<Eigen::Quaterniond> q(nb);
  for (auto& r : q) r = random_rotation(g);
  SparseWeights w;
  std::uniform_real_distribution<double> u(0.05, 1);
  for (int f = 0; f < nf; ++f) {
    const int k = 1 + static_cast<int>(g() % 5);
    std::vector<double> h(k);
    double t = 0;
    for (double& x : h) t += (x = u(g));
    std::sort(h.begin(), h.end(), std::greater<double>());
    for (int i = 0; i < k; ++i) {
      w.bone.push_back((f + 2 * i) % nb);
      w.weight.push_back(h[i] / t);
    }
    w.offset.push_back(static_cast<int>(w.bone.size()));
  }
  // The oracle: each face alone through blended_face_rotation, the sum formed as blend_rotations does.
  std::vector<Eigen::Matrix3d> expect(nf);
  for (int f = 0; f < nf; ++f) {
    const int e0 = w.offset[f], e1 = w.offset[f + 1], d = w.bone[e0];
    if (e1 - e0 == 1) {
      expect[f] = q[d].toRotationMatrix();
      continue;
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0;
    for (int e = e0; e < e1; ++e) total += w.weight[e];
    for (int e = e0 + 1; e < e1; ++e) sum += w.weight[e] * rotation_vector_from_quaternion(q[d].conjugate() * q[w.bone[e]]);
    expect[f] = blended_face_rotation(q[d], sum, total);
  }
  for (int threads : {1, 2, 3}) {
    set_thread_count(threads);
    const std::vector<Eigen::Matrix3d> R = blend_rotations(w, q);
    long differ = 0;
    for (int f = 0; f < nf; ++f) differ += same_bits(R[f], expect[f]) ? 0 : 1;
    INFO(threads << " threads");
    CHECK(differ == 0);
  }
  set_thread_count(0);
}
