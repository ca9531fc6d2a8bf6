// Render vertices of per-corner texture coordinates (corner_split.hpp).
#include "gltf/corner_split.hpp"

#include <map>
#include <tuple>

#include "core/error.hpp"

namespace deform {

CornerSplit split_corners_by_uv(const Eigen::MatrixXi& F, const Eigen::MatrixXd& corner_uv) {
  if (corner_uv.rows() != 3 * F.rows() || corner_uv.cols() != 2)
    throw InternalError("split_corners_by_uv", std::to_string(corner_uv.rows()) + " by " + std::to_string(corner_uv.cols()) +
                                                   " corner coordinates for " + std::to_string(F.rows()) + " faces");
  CornerSplit out;
  out.F.resize(F.rows(), 3);
  std::map<std::tuple<int, double, double>, int> index;  // exact coordinates: a seam is a difference
  std::vector<Eigen::Vector2d> uv;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index row = 3 * f + c;
      const auto key = std::make_tuple(F(f, c), corner_uv(row, 0), corner_uv(row, 1));
      const auto [it, fresh] = index.emplace(key, static_cast<int>(out.source.size()));
      if (fresh) {
        out.source.push_back(F(f, c));
        uv.emplace_back(corner_uv(row, 0), corner_uv(row, 1));
      }
      out.F(f, c) = it->second;
    }
  out.uv.resize(static_cast<Eigen::Index>(uv.size()), 2);
  for (size_t r = 0; r < uv.size(); ++r) out.uv.row(static_cast<Eigen::Index>(r)) = uv[r].transpose();
  return out;
}

Eigen::MatrixXd gather_rows(const Eigen::MatrixXd& V, const std::vector<int>& source) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(source.size()), V.cols());
  for (size_t r = 0; r < source.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = V.row(source[r]);
  return out;
}

}  // namespace deform
