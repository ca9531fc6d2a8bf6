#include "planar/coordinate_field.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "planar/cauchy_green.hpp"

namespace deform {

CoordinateField coordinate_field(const Cage& cage, const Eigen::MatrixXcd& combine, int j, std::complex<double> origin,
                                 double spacing, int width, int height) {
  const long n = cage.z.size();
  if (combine.size() > 0 && combine.rows() != n)
    throw InternalError("coordinate_field", "the combination matrix has " + std::to_string(combine.rows()) +
                                                " rows; the cage has " + std::to_string(n) + " vertices");
  const long s = combine.size() > 0 ? combine.cols() : n;
  if (j < 0 || j >= s)
    throw InternalError("coordinate_field", "function " + std::to_string(j) + " does not exist (there are " +
                                                std::to_string(s) + ")");
  Eigen::VectorXcd column = combine.size() > 0 ? Eigen::VectorXcd(combine.col(j)) : Eigen::VectorXcd::Unit(n, j);
  CoordinateField f;
  f.width = width;
  f.height = height;
  const long m = static_cast<long>(width) * height;
  Eigen::VectorXcd all(m);
  for (long i = 0; i < m; ++i) all[i] = origin + spacing * std::complex<double>(static_cast<double>(i % width), static_cast<double>(i / width));
  f.valid = inside_cage(cage, all);
  f.value = Eigen::VectorXcd::Zero(m);
  std::vector<long> idx;
  for (long i = 0; i < m; ++i)
    if (f.valid[i]) idx.push_back(i);
  const long block = 8192;  // 8192 x n complex: about 20 MB for n = 150
  for (long b = 0; b < static_cast<long>(idx.size()); b += block) {
    const long len = std::min<long>(block, static_cast<long>(idx.size()) - b);
    Eigen::VectorXcd pts(len);
    for (long k = 0; k < len; ++k) pts[k] = all[idx[b + k]];
    const Eigen::VectorXcd v = cauchy_green(cage, pts) * column;
    for (long k = 0; k < len; ++k) f.value[idx[b + k]] = v[k];
  }
  return f;
}

}  // namespace deform
