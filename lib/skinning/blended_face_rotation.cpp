// Compiled with -ffp-contract=off (skinning/module.cmake): a fused multiply-add would round once
// where the one-face route rounds twice.
#include "skinning/blended_face_rotation.hpp"

#include <cmath>
#include <limits>

#include "skinning/rotation_keys.hpp"

namespace deform {

Eigen::Matrix3d blended_face_rotation(const Eigen::Quaterniond& dominant, Eigen::Vector3d sum, double total) {
  // Weights sum to 1 after truncation; dividing by the total keeps untruncated fields (whose sums
  // carry rounding) a true weighted mean of the relative rotations.
  if (total != 0) sum /= total;
  return (dominant * quaternion_from_rotation_vector(sum)).toRotationMatrix();
}

#if defined(EIGEN_VECTORIZE_SSE) || EIGEN_ARCH_ARM64
void blended_face_rotation_pair(const Eigen::Quaterniond& dominant0, const Eigen::Vector3d& sum0, double total0,
                                const Eigen::Quaterniond& dominant1, const Eigen::Vector3d& sum1, double total1,
                                Eigen::Matrix3d& R0, Eigen::Matrix3d& R1) {
  using Lanes = Eigen::Array2d;  // lane 0: face 0, lane 1: face 1
  const auto one_by_one = [&] {
    R0 = blended_face_rotation(dominant0, sum0, total0);
    R1 = blended_face_rotation(dominant1, sum1, total1);
  };
  // s / total; x / 1 is x, so a zero total divides by 1 instead of skipping.
  const Lanes total(total0 != 0 ? total0 : 1.0, total1 != 0 ? total1 : 1.0);
  const Lanes x = Lanes(sum0.x(), sum1.x()) / total, y = Lanes(sum0.y(), sum1.y()) / total,
              z = Lanes(sum0.z(), sum1.z()) / total;
  // Eigen's stableNorm of a 3-vector: m = max |s_i|, m sqrt(sum (s_i / m)^2) with 1/m precomputed;
  // for finite m > 0 whose reciprocal is finite its rescaling branches all fall through.
  const double highest = std::numeric_limits<double>::max();
  const Lanes m = x.abs().max(y.abs()).max(z.abs());
  const Lanes inv = Lanes::Ones() / m;
  if (!((m > 0).all() && (m <= highest).all() && (inv <= highest).all())) return one_by_one();
  const Lanes xs = x * inv, ys = y * inv, zs = z * inv;
  const Lanes angle = m * (xs * xs + ys * ys + zs * zs).sqrt();
  if (!(angle >= 1e-300).all()) return one_by_one();  // quaternion_from_rotation_vector's identity
  // Quaternion(AngleAxisd(angle, s / angle)): w = cos(angle / 2), v = sin(angle / 2) (s / angle).
  const Lanes ax = x / angle, ay = y / angle, az = z / angle;
  const Lanes half = 0.5 * angle;
  const Lanes c(std::cos(half[0]), std::cos(half[1])), s(std::sin(half[0]), std::sin(half[1]));
  const Lanes bw = c, bx = s * ax, by = s * ay, bz = s * az;
  // a b with a = R_1, in the association of Eigen's vectorised quat_product for doubles.
  const Lanes aw(dominant0.w(), dominant1.w()), a_x(dominant0.x(), dominant1.x()),
      a_y(dominant0.y(), dominant1.y()), a_z(dominant0.z(), dominant1.z());
  const Lanes qx = (aw * bx + a_y * bz) - (a_z * by - a_x * bw);
  const Lanes qy = (aw * by + a_y * bw) + (a_z * bx - a_x * bz);
  const Lanes qz = (aw * bz - a_y * bx) + (a_z * bw + a_x * by);
  const Lanes qw = (aw * bw - a_y * by) - (a_z * bz + a_x * bx);
  // Quaternion::toRotationMatrix.
  const Lanes tx = 2.0 * qx, ty = 2.0 * qy, tz = 2.0 * qz;
  const Lanes twx = tx * qw, twy = ty * qw, twz = tz * qw;
  const Lanes txx = tx * qx, txy = ty * qx, txz = tz * qx;
  const Lanes tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  const Lanes r00 = 1.0 - (tyy + tzz), r01 = txy - twz, r02 = txz + twy;
  const Lanes r10 = txy + twz, r11 = 1.0 - (txx + tzz), r12 = tyz - twx;
  const Lanes r20 = txz - twy, r21 = tyz + twx, r22 = 1.0 - (txx + tyy);
  R0 << r00[0], r01[0], r02[0], r10[0], r11[0], r12[0], r20[0], r21[0], r22[0];
  R1 << r00[1], r01[1], r02[1], r10[1], r11[1], r12[1], r20[1], r21[1], r22[1];
}
#else
// Without Eigen's vectorised quaternion product the one-face route associates differently; keep it.
void blended_face_rotation_pair(const Eigen::Quaterniond& dominant0, const Eigen::Vector3d& sum0, double total0,
                                const Eigen::Quaterniond& dominant1, const Eigen::Vector3d& sum1, double total1,
                                Eigen::Matrix3d& R0, Eigen::Matrix3d& R1) {
  R0 = blended_face_rotation(dominant0, sum0, total0);
  R1 = blended_face_rotation(dominant1, sum1, total1);
}
#endif

}  // namespace deform
