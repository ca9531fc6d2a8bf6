#include "planar/derivative_sample.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "planar/quality.hpp"

namespace deform {

Eigen::Index derivative_sample_stride(Eigen::Index m, Eigen::Index max_points) {
  if (max_points < 1)
    throw InternalError("derivative_sample_stride", "max_points is " + std::to_string(max_points) + "; it must be >= 1");
  return std::max<Eigen::Index>(1, (m + max_points - 1) / max_points);
}

Eigen::VectorXcd derivative_sample_points(const Cage& cage, const Eigen::VectorXcd& points, Eigen::Index max_points) {
  const Eigen::VectorXi off = points_off_vertices(cage, points);
  const Eigen::Index stride = derivative_sample_stride(off.size(), max_points);
  Eigen::VectorXcd zo((off.size() + stride - 1) / stride);
  for (Eigen::Index i = 0; i < zo.size(); ++i) zo[i] = points[off[i * stride]];
  return zo;
}

}  // namespace deform
