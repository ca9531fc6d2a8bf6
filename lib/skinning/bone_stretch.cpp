// Poses beyond rotation: polar stretches and their log-space blend (bone_stretch.hpp).
#include "skinning/bone_stretch.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/example_encoding.hpp"

namespace deform {

bool is_rotation(const Eigen::Matrix3d& A) {
  const Eigen::Matrix3d E = A.transpose() * A - Eigen::Matrix3d::Identity();
  return E.allFinite() && E.cwiseAbs().maxCoeff() <= 1e-12 && A.determinant() > 0;
}

void bone_polar(const Eigen::Matrix3d& A, Eigen::Matrix3d& R, Eigen::Matrix3d& S) {
  if (!A.allFinite() || !polar_decomposition(A, R, S))
    throw InputError("bone transform", "a bone's linear part has determinant " + std::to_string(A.determinant()) +
                                           ": it mirrors or collapses the bone, so it has no rotation");
}

Eigen::Matrix3d log_spd(const Eigen::Matrix3d& S) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  const Eigen::Vector3d l = es.eigenvalues().array().log();
  return es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
}

Eigen::Matrix3d exp_symmetric(const Eigen::Matrix3d& L) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(L);
  const Eigen::Vector3d e = es.eigenvalues().array().exp();
  return es.eigenvectors() * e.asDiagonal() * es.eigenvectors().transpose();
}

BoneStretches bone_stretches(const BoneTransforms& transforms) {
  BoneStretches out;
  bool rigid = true;
  for (const Eigen::Affine3d& T : transforms) rigid = rigid && is_rotation(T.linear());
  if (rigid) return out;
  out.stretch.assign(transforms.size(), Eigen::Matrix3d::Identity());
  out.log_stretch.assign(transforms.size(), Eigen::Matrix3d::Zero());
  for (size_t b = 0; b < transforms.size(); ++b) {
    if (is_rotation(transforms[b].linear())) continue;
    Eigen::Matrix3d R;
    bone_polar(transforms[b].linear(), R, out.stretch[b]);
    out.log_stretch[b] = log_spd(out.stretch[b]);
  }
  return out;
}

std::vector<Eigen::Matrix3d> blend_stretches(const SparseWeights& weights, const BoneStretches& stretches) {
  const int nb = static_cast<int>(stretches.stretch.size());
  for (int b : weights.bone)
    if (b < 0 || b >= nb)
      throw InternalError("blend_stretches", "a face weight names bone " + std::to_string(b) + "; the pose has " +
                                                 std::to_string(nb) + " stretches");
  std::vector<Eigen::Matrix3d> S(static_cast<size_t>(weights.rows()));
  parallel_for(weights.rows(), 2048, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      const int e0 = weights.offset[f], e1 = weights.offset[f + 1];
      if (e0 == e1) {
        S[f].setIdentity();
        continue;
      }
      if (e1 - e0 == 1) {
        S[f] = stretches.stretch[weights.bone[e0]];
        continue;
      }
      // As blend_rotations: dividing by the total keeps untruncated fields a true weighted mean.
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      double total = 0;
      for (int e = e0; e < e1; ++e) {
        sum += weights.weight[e] * stretches.log_stretch[weights.bone[e]];
        total += weights.weight[e];
      }
      S[f] = total != 0 ? exp_symmetric(sum / total) : Eigen::Matrix3d::Identity();
    }
  });
  return S;
}

}  // namespace deform
