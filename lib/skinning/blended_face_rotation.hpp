#pragma once
// The last step of the per-face rotation blend (thesis section 2.3.2): from the weighted sum of a
// face's relative log vectors to its rotation matrix, R(f) = R_1 exp(sum_k h_k log(R_1^{-1} R_k)).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace deform {

/// One face: R_1 exp(s / total), as a rotation matrix. `total` is the face's weight sum (s is not
/// divided when it is 0); exp goes through quaternion_from_rotation_vector.
///
/// @param dominant  unit quaternion R_1 of the face's dominant bone
/// @param sum       3-vector sum_k h_k log(R_1^{-1} R_k) (k over the other bones)
/// @param total     sum of the face's weights
/// @return          3x3 rotation
Eigen::Matrix3d blended_face_rotation(const Eigen::Quaterniond& dominant, Eigen::Vector3d sum, double total);

/// Two faces at once, bit for bit blended_face_rotation of each: the same IEEE operations in the
/// same order (Eigen's stableNorm, AngleAxis to quaternion, its SSE2 / NEON quaternion product,
/// toRotationMatrix), one face per lane of a 2-double register. The one-face chain of divisions, a
/// square root and sin/cos is latency-bound; two independent faces keep the units busy, at about
/// 0.7x the time per face (scripts/bench/bench_rotation_blend). A lane whose norm needs
/// stableNorm's rescaling (zero, subnormal, huge or non-finite sums) sends both faces through
/// blended_face_rotation.
///
/// @param dominant0, sum0, total0  the first face, as blended_face_rotation
/// @param dominant1, sum1, total1  the second face
/// @param R0, R1                   out: their 3x3 rotations
void blended_face_rotation_pair(const Eigen::Quaterniond& dominant0, const Eigen::Vector3d& sum0, double total0,
                                const Eigen::Quaterniond& dominant1, const Eigen::Vector3d& sum1, double total1,
                                Eigen::Matrix3d& R0, Eigen::Matrix3d& R1);

}  // namespace deform
