#include "skinning/pose_space_displacement.hpp"

#include <Eigen/LU>
#include <vector>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/blend_skinning.hpp"

namespace deform {

Eigen::MatrixXd rest_frame_displacement(const Eigen::MatrixXd& rest, const SparseWeights& weights,
                                        const BoneTransforms& transforms, const Eigen::MatrixXd& example,
                                        const std::string& source, const std::string& where) {
  if (example.rows() != rest.rows() || example.cols() != 3)
    throw InputError(source, "the example has " + std::to_string(example.rows()) + " vertices; the rest mesh has " +
                                 std::to_string(rest.rows()) + where);
  if (weights.rows() != rest.rows())
    throw InternalError("rest_frame_displacement", "weights for " + std::to_string(weights.rows()) +
                                                       " vertices; the mesh has " + std::to_string(rest.rows()));
  Eigen::MatrixXd d(rest.rows(), 3);
  std::vector<char> singular(static_cast<size_t>(rest.rows()), 0);
  parallel_for(rest.rows(), 4096, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      // The same blended 3x4 transform as linear_blend_skinning, inverted.
      Eigen::Matrix<double, 3, 4> M = Eigen::Matrix<double, 3, 4>::Zero();
      for (int e = weights.offset[i]; e < weights.offset[i + 1]; ++e)
        M += weights.weight[e] * transforms.at(static_cast<size_t>(weights.bone[e])).matrix().topRows<3>();
      const Eigen::Matrix3d A = M.leftCols<3>();
      const double scale = A.norm();
      if (!(std::abs(A.determinant()) > 1e-12 * scale * scale * scale)) {
        singular[static_cast<size_t>(i)] = 1;
        d.row(i).setZero();
        continue;
      }
      d.row(i) = (A.lu().solve(example.row(i).transpose() - M.col(3)) - rest.row(i).transpose()).transpose();
    }
  });
  // The lowest such vertex, whatever the thread count.
  for (size_t i = 0; i < singular.size(); ++i)
    if (singular[i])
      throw InputError(source, "the blended skinning transform of the example's pose is singular at vertex " +
                                 std::to_string(i) +
                                 " (linear blend skinning collapses there): it has no rest-frame displacement" + where);
  return d;
}

WpsdModel vertex_wpsd_model(const Eigen::MatrixXd& W, const Eigen::VectorXi& bone_parent, const Eigen::MatrixXd& poses) {
  return wpsd_model(joint_influences(W, bone_parent), poses);
}

Eigen::MatrixXd blend_displacements(const Eigen::MatrixXd& weights, const std::vector<Eigen::MatrixXd>& displacements) {
  const long nv = weights.rows();
  if (weights.cols() != static_cast<long>(displacements.size()) + 1)
    throw InternalError("blend_displacements", std::to_string(weights.cols()) + " weights per vertex for " +
                                                   std::to_string(displacements.size()) + " examples");
  for (const Eigen::MatrixXd& d : displacements)
    if (d.rows() != nv || d.cols() != 3)
      throw InternalError("blend_displacements", "a displacement is not " + std::to_string(nv) + " by 3");
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(nv, 3);
  for (size_t j = 0; j < displacements.size(); ++j)
    out += displacements[j].cwiseProduct(weights.col(static_cast<Eigen::Index>(j) + 1).replicate(1, 3));
  return out;
}

Eigen::MatrixXd pose_space_displacement(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& displacement,
                                        const SparseWeights& weights, const BoneTransforms& transforms) {
  if (displacement.rows() != rest.rows() || displacement.cols() != 3)
    throw InternalError("pose_space_displacement", "the displacement is not " + std::to_string(rest.rows()) + " by 3");
  return linear_blend_skinning(rest + displacement, weights, transforms);
}

}  // namespace deform
