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

Eigen::Matrix3d exp_symmetric_eigen(const Eigen::Matrix3d& L) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(L);
  const Eigen::Vector3d e = es.eigenvalues().array().exp();
  return es.eigenvectors() * e.asDiagonal() * es.eigenvectors().transpose();
}

Eigen::Matrix3d exp_symmetric(const Eigen::Matrix3d& L) {
  // Scaling and squaring of the Taylor series (Moler & Van Loan's "method 3"): exp L = (exp L/2^s)^(2^s)
  // with a = |L/2^s| <= 1/2 in the max-row-sum norm, the series cut at the degree m whose remainder
  // bound a^(m+1)/(m+1)! is below 2^-60 (the sum's norm is >= e^-1/2), summed by Horner's rule.
  // Why not the eigen-decomposition: a face's blended log-stretch is tiny for most real rigs (float
  // bone matrices: |L| ~ 1e-7, degree 2, one 3x3 product), and the iterative 3x3 eigensolver was a
  // third of a Poisson frame of a skinned asset. Beyond |L| = 64 (a stretch of e^64) the squarings
  // would amplify rounding: the eigen route is used there.
  const double n = L.cwiseAbs().rowwise().sum().maxCoeff();
  if (n == 0) return Eigen::Matrix3d::Identity();
  if (!(n <= 64)) {
    const Eigen::Matrix3d E = exp_symmetric_eigen(L);
    return 0.5 * (E + E.transpose());
  }
  const int s = n > 0.5 ? std::ilogb(n) + 2 : 0;  // n / 2^s < 1/2
  const double a = std::ldexp(n, -s);
  const Eigen::Matrix3d A = std::ldexp(1.0, -s) * L;
  int m = 1;
  for (double bound = a * a / 2; bound > 0x1p-60 && m < 30; bound *= a / (m + 2)) ++m;
  // E = I + A (I + A/2 (I + ... (I + A/m))), from the inside out.
  Eigen::Matrix3d E = Eigen::Matrix3d::Identity() + A * (1.0 / m);
  for (int k = m - 1; k >= 1; --k) {
    Eigen::Matrix3d P = (A * E).eval();
    E = Eigen::Matrix3d::Identity() + P * (1.0 / k);
  }
  for (int i = 0; i < s; ++i) E = (E * E).eval();
  return 0.5 * (E + E.transpose());  // symmetric to the bit, as the exact exponential is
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
