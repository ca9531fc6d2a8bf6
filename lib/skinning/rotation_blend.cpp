#include "skinning/rotation_blend.hpp"

#include <cmath>

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/blended_face_rotation.hpp"
#include "skinning/bone_stretch.hpp"
#include "skinning/rotation_keys.hpp"

namespace deform {

std::vector<Eigen::Quaterniond> bone_rotations(const BoneTransforms& transforms) {
  std::vector<Eigen::Quaterniond> q(transforms.size());
  for (size_t b = 0; b < transforms.size(); ++b) {
    const Eigen::Matrix3d& A = transforms[b].linear();
    if (is_rotation(A)) {
      q[b] = Eigen::Quaterniond(A).normalized();  // rigid: exactly the arithmetic of rotation-only poses
      continue;
    }
    Eigen::Matrix3d R, S;
    bone_polar(A, R, S);  // A = R S (thesis 2.3.2): the stretch is blended apart
    q[b] = Eigen::Quaterniond(R).normalized();
  }
  return q;
}

Eigen::Vector3d rotation_vector_near(const Eigen::Quaterniond& q, const Eigen::Vector3d& hint) {
  const Eigen::Vector3d v = rotation_vector_from_quaternion(q);
  const double theta = v.norm();
  Eigen::Vector3d u;
  if (theta > 1e-12)
    u = v / theta;
  else if (hint.norm() > 1e-12)
    u = hint.normalized();  // identity rotation: any axis; the hint's gives whole turns about it
  else
    return v;
  // |u phi - hint|^2 is smallest at phi = u.hint; phi must be theta + 2 pi n.
  const double n = std::round((u.dot(hint) - theta) / (2 * kPi));
  return u * (theta + 2 * kPi * n);
}

std::vector<Eigen::Vector3d> unwrapped_rotation_vectors(const Skeleton& skeleton, const Eigen::MatrixXd& rotvecs) {
  const int nb = skeleton.bone_count();
  if (rotvecs.rows() != nb || rotvecs.cols() != 3)
    throw InternalError("unwrapped_rotation_vectors", "the pose has " + std::to_string(rotvecs.rows()) +
                                                          " rotation vectors; the skeleton has " + std::to_string(nb) +
                                                          " bones");
  std::vector<Eigen::Vector3d> a(nb);
  for (int i = 0; i < nb; ++i) {
    const int b = skeleton.order(i), p = skeleton.bone_parent(b);
    a[b] = rotvecs.row(b).transpose() + (p < 0 ? Eigen::Vector3d::Zero() : a[p]);
  }
  return a;
}

std::vector<Eigen::Matrix3d> blend_rotations(const SparseWeights& weights,
                                             const std::vector<Eigen::Quaterniond>& rotations,
                                             const std::vector<Eigen::Vector3d>* unwrapped) {
  const int nb = static_cast<int>(rotations.size());
  if (unwrapped && static_cast<int>(unwrapped->size()) != nb)
    throw InternalError("blend_rotations", "blend_rotations got " + std::to_string(unwrapped->size()) +
                                               " unwrapping hints for " + std::to_string(nb) + " bones");
  auto relative = [&](int a, int b) -> Eigen::Vector3d {
    const Eigen::Quaterniond r = rotations[a].conjugate() * rotations[b];
    return unwrapped ? rotation_vector_near(r, (*unwrapped)[b] - (*unwrapped)[a]) : rotation_vector_from_quaternion(r);
  };
  for (int b : weights.bone)
    if (b < 0 || b >= nb)
      throw InternalError("blend_rotations", "a face weight names bone " + std::to_string(b) + "; the pose has " +
                                                 std::to_string(nb) + " rotations");
  // log(R_a^{-1} R_b) depends only on the bone pair: with tens of bones a #B x #B table per frame
  // (784 logs for the human) replaces an atan2 per face and weight.
  const bool table = nb <= 256;
  std::vector<Eigen::Vector3d> rel;
  if (table) {
    rel.resize(static_cast<size_t>(nb) * nb);
    for (int a = 0; a < nb; ++a)
      for (int b = 0; b < nb; ++b)
        rel[static_cast<size_t>(a) * nb + b] = relative(a, b);
  }
  const int nf = weights.rows();
  std::vector<Eigen::Matrix3d> M(nb);  // most faces feel one bone after truncation: R(f) = R_d
  for (int b = 0; b < nb; ++b) M[b] = rotations[b].toRotationMatrix();
  std::vector<Eigen::Matrix3d> R(nf);
  parallel_for(nf, 2048, [&](long begin, long end) {
    // Blended faces go through the exponential two at a time (blended_face_rotation_pair, the same
    // bits as one at a time): `held` waits for the next one.
    long held = -1;
    int held_bone = 0;
    Eigen::Vector3d held_sum;
    double held_total = 0;
    for (long f = begin; f < end; ++f) {
      const int e0 = weights.offset[f], e1 = weights.offset[f + 1];
      if (e0 == e1) {
        R[f].setIdentity();
        continue;
      }
      const int d = weights.bone[e0];
      if (e1 - e0 == 1) {
        R[f] = M[d];
        continue;
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double total = 0;
      for (int e = e0; e < e1; ++e) total += weights.weight[e];
      for (int e = e0 + 1; e < e1; ++e) {
        const int b = weights.bone[e];
        const Eigen::Vector3d r = table ? rel[static_cast<size_t>(d) * nb + b] : relative(d, b);
        sum += weights.weight[e] * r;
      }
      if (held < 0) {
        held = f;
        held_bone = d;
        held_sum = sum;
        held_total = total;
        continue;
      }
      blended_face_rotation_pair(rotations[held_bone], held_sum, held_total, rotations[d], sum, total, R[held], R[f]);
      held = -1;
    }
    if (held >= 0) R[held] = blended_face_rotation(rotations[held_bone], held_sum, held_total);
  });
  return R;
}

}  // namespace deform
