#include "core/row_blocked_product.hpp"

#include "core/parallel.hpp"

namespace deform {

Eigen::MatrixXcd row_blocked_product(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B) {
  const Eigen::Index m = A.rows(), blocks = (m + kProductRowBlock - 1) / kProductRowBlock;
  Eigen::MatrixXcd C(m, B.cols());
  parallel_for(static_cast<long>(blocks), 1, [&](long b, long e) {
    for (long i = b; i < e; ++i) {
      const Eigen::Index r0 = i * kProductRowBlock, len = std::min(kProductRowBlock, m - r0);
      C.middleRows(r0, len).noalias() = A.middleRows(r0, len) * B;
    }
  });
  return C;
}

}  // namespace deform
