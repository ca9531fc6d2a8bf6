// The linear parts of the Poisson stitch (eq. 2.3) on their own and their adjoints: what a
// least-squares fit through the stitch needs (the anchors' vertex-space fit, anchor_vertex_fit.cpp).
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/poisson_stitch.hpp"

namespace deform {

Eigen::MatrixXd PoissonStitcher::solve_reduced(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd X;
  ReducedWork work;
  solve_reduced(b, X, work);
  return X;
}

void PoissonStitcher::solve_reduced(const Eigen::MatrixXd& b, Eigen::MatrixXd& X, ReducedWork& work) const {
  if (b.rows() != nv_ || b.cols() != 3)
    throw InputError("", "Poisson solve got a " + std::to_string(b.rows()) + " by " + std::to_string(b.cols()) +
                             " right-hand side; the mesh has " + std::to_string(nv_) + " vertices (by 3)");
  work.resize(nfree_, 3);
  for (int i = 0; i < nfree_; ++i) work.row(f_.perm[i]) = b.row(free_vertex_[i]);
  back_substitute(work);
  X.setZero(nv_, 3);
  for (int i = 0; i < nfree_; ++i) X.row(free_vertex_[i]) = work.row(f_.perm[i]);
}

std::vector<Eigen::Matrix3d> PoissonStitcher::divergence_adjoint(const Eigen::MatrixXd& y) const {
  if (y.rows() != nv_ || y.cols() != 3)
    throw InputError("", "divergence adjoint got " + std::to_string(y.rows()) + " by " + std::to_string(y.cols()) +
                             " values; the mesh has " + std::to_string(nv_) + " vertices (by 3)");
  std::vector<Eigen::Matrix3d> G(F_.rows());
  // Per face, no sums across faces: the same bytes for any thread count.
  parallel_for(static_cast<long>(F_.rows()), 4096, [&](long begin, long end) {
    for (long f = begin; f < end; ++f) {
      G[f] = divergence_adjoint_of_face(y, f);
    }
  });
  return G;
}

}  // namespace deform
