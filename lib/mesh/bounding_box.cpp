#include "mesh/bounding_box.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace deform {

double bounding_box_diagonal(const Eigen::MatrixXd& V) {
  if (V.rows() > 0 && V.cols() != 3)
    throw InternalError("bounding_box_diagonal",
                        "positions must be #V by 3, got " + std::to_string(V.cols()) + " columns");
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(INFINITY), hi = -lo;
  bool any = false;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::RowVector3d p = V.row(i);
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    any = true;
  }
  return any ? (hi - lo).norm() : 0.0;
}

}  // namespace deform
