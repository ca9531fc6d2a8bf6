// The linear parts of the Poisson stitch (eq. 2.3) on their own and their adjoints: what a
// least-squares fit through the stitch needs (the anchors' vertex-space fit, anchor_vertex_fit.cpp).
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "skinning/ldlt_substitute.hpp"
#include "skinning/poisson_stitch.hpp"

namespace deform {

Eigen::MatrixXd PoissonStitcher::solve_reduced(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd X;
  std::vector<double> work;
  solve_reduced({&b}, {&X}, work);
  return X;
}

void PoissonStitcher::solve_reduced(const std::vector<const Eigen::MatrixXd*>& b, const std::vector<Eigen::MatrixXd*>& X,
                                    std::vector<double>& work) const {
  const int k = static_cast<int>(b.size());
  if (k < 1 || k > 4 || X.size() != b.size())
    throw InternalError("PoissonStitcher::solve_reduced", "batched Poisson solve got " + std::to_string(b.size()) +
                                                              " right-hand sides and " + std::to_string(X.size()) +
                                                              " outputs; it takes 1 to 4 of each");
  for (const Eigen::MatrixXd* m : b)
    if (m->rows() != nv_ || m->cols() != 3)
      throw InternalError("PoissonStitcher::solve_reduced",
                          "Poisson solve got a " + std::to_string(m->rows()) + " by " + std::to_string(m->cols()) +
                              " right-hand side; the mesh has " + std::to_string(nv_) + " vertices (by 3)");
  const int cols = 3 * k;
  work.resize(static_cast<size_t>(nfree_) * cols);
  for (int i = 0; i < nfree_; ++i) {
    double* row = work.data() + static_cast<size_t>(cols) * f_.perm[i];
    for (int j = 0; j < k; ++j)
      for (int c = 0; c < 3; ++c) row[3 * j + c] = (*b[j])(free_vertex_[i], c);
  }
  const int* lc = f_.lcol.data;
  const int* lr = f_.lrow.data;
  const double* lv = f_.lval.data;
  const double* di = f_.dinv.data;
  switch (k) {
    case 1: ldlt_substitute<3>(nfree_, lc, lr, lv, di, work.data()); break;
    case 2: ldlt_substitute<6>(nfree_, lc, lr, lv, di, work.data()); break;
    case 3: ldlt_substitute<9>(nfree_, lc, lr, lv, di, work.data()); break;
    default: ldlt_substitute<12>(nfree_, lc, lr, lv, di, work.data()); break;
  }
  for (int j = 0; j < k; ++j) X[j]->setZero(nv_, 3);
  for (int i = 0; i < nfree_; ++i) {
    const double* row = work.data() + static_cast<size_t>(cols) * f_.perm[i];
    for (int j = 0; j < k; ++j)
      for (int c = 0; c < 3; ++c) (*X[j])(free_vertex_[i], c) = row[3 * j + c];
  }
}

std::vector<Eigen::Matrix3d> PoissonStitcher::divergence_adjoint(const Eigen::MatrixXd& y) const {
  if (y.rows() != nv_ || y.cols() != 3)
    throw InternalError("PoissonStitcher::divergence_adjoint",
                        "divergence adjoint got " + std::to_string(y.rows()) + " by " + std::to_string(y.cols()) +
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
