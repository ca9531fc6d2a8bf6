#include "skinning/rotation_blend.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/rotation_keys.hpp"

namespace deform {

std::vector<Eigen::Quaterniond> bone_rotations(const BoneTransforms& transforms) {
  std::vector<Eigen::Quaterniond> q(transforms.size());
  for (size_t b = 0; b < transforms.size(); ++b) q[b] = Eigen::Quaterniond(transforms[b].linear()).normalized();
  return q;
}

std::vector<Eigen::Matrix3d> blend_rotations(const SparseWeights& weights,
                                             const std::vector<Eigen::Quaterniond>& rotations) {
  const int nb = static_cast<int>(rotations.size());
  for (int b : weights.bone)
    if (b < 0 || b >= nb)
      throw InputError("", "a face weight names bone " + std::to_string(b) + "; the pose has " + std::to_string(nb) +
                               " rotations");
  // log(R_a^{-1} R_b) depends only on the bone pair: with tens of bones a #B x #B table per frame
  // (784 logs for the human) replaces an atan2 per face and weight.
  const bool table = nb <= 256;
  std::vector<Eigen::Vector3d> rel;
  if (table) {
    rel.resize(static_cast<size_t>(nb) * nb);
    for (int a = 0; a < nb; ++a)
      for (int b = 0; b < nb; ++b)
        rel[static_cast<size_t>(a) * nb + b] = rotation_vector_from_quaternion(rotations[a].conjugate() * rotations[b]);
  }
  const int nf = weights.rows();
  std::vector<Eigen::Matrix3d> R(nf);
  parallel_for(nf, 2048, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      const int e0 = weights.offset[f], e1 = weights.offset[f + 1];
      if (e0 == e1) {
        R[f].setIdentity();
        continue;
      }
      const int d = weights.bone[e0];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double total = 0;
      for (int e = e0; e < e1; ++e) total += weights.weight[e];
      for (int e = e0 + 1; e < e1; ++e) {
        const int b = weights.bone[e];
        const Eigen::Vector3d r = table ? rel[static_cast<size_t>(d) * nb + b]
                                        : rotation_vector_from_quaternion(rotations[d].conjugate() * rotations[b]);
        sum += weights.weight[e] * r;
      }
      // Weights sum to 1 after truncation; dividing by the total keeps untruncated fields (whose
      // sums carry rounding) a true weighted mean of the relative rotations.
      if (total != 0) sum /= total;
      R[f] = (rotations[d] * quaternion_from_rotation_vector(sum)).toRotationMatrix();
    }
  });
  return R;
}

}  // namespace deform
