#include "planar/map_points.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace deform {
namespace {

template <class Mat, class Vec>
Vec map_rows(const Mat& K, const Vec& c) {
  Vec g(K.rows());
  // Fixed 4096-row blocks, whatever the thread count: a row's arithmetic then never depends on where
  // a thread's chunk starts (Eigen's GEMV treats a block's leading and trailing rows differently).
  // K is column-major, so each block streams n column pieces of 64 KB (double), long runs for the
  // prefetcher.
  const long blk = 4096, blocks = (K.rows() + blk - 1) / blk;
  parallel_for(blocks, 1, [&](long b, long e) {
    for (long i = b; i < e; ++i) {
      const long r = i * blk, len = std::min(blk, K.rows() - r);
      g.segment(r, len).noalias() = K.middleRows(r, len) * c;
    }
  });
  return g;
}

}  // namespace

Eigen::VectorXcd map_points(const Eigen::MatrixXcd& K, const Eigen::VectorXcd& c) { return map_rows(K, c); }
Eigen::VectorXcf map_points(const Eigen::MatrixXcf& K, const Eigen::VectorXcf& c) { return map_rows(K, c); }

}  // namespace deform
