#pragma once
// The brute-force oracle of "does a mapped triangulation cover some point twice": for each point of a
// sample (every triangle's centroid and an even grid over the bounding box), the count of mapped
// triangles that strictly contain it. No boundary, no orientation argument: the second method
// against planar_job/boundary_crossings' image_overlaps.
#include <Eigen/Core>
#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace deform_test {

/// The most mapped triangles strictly containing one sample point (points on a shared edge are in
/// neither triangle, so an edge is never counted twice).
///
/// @param xy    #V by 2 mapped positions
/// @param F     #F by 3 triangles
/// @param grid  grid points per side of the bounding box
inline int max_cover(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F, int grid = 200) {
  const auto contains = [&](Eigen::Index f, double x, double y) {
    double s[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector2d a = xy.row(F(f, k)), b = xy.row(F(f, (k + 1) % 3));
      s[k] = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    }
    return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0);
  };
  std::vector<Eigen::RowVector2d> probes;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    probes.push_back((xy.row(F(f, 0)) + xy.row(F(f, 1)) + xy.row(F(f, 2))) / 3);
  const Eigen::RowVector2d lo = xy.colwise().minCoeff(), hi = xy.colwise().maxCoeff();
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j)
      probes.emplace_back(lo[0] + (hi[0] - lo[0]) * (i + 0.5) / grid, lo[1] + (hi[1] - lo[1]) * (j + 0.5) / grid);
  // bounding boxes first: most triangles are far from most probes
  Eigen::MatrixXd box(F.rows(), 4);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    box(f, 0) = std::min({xy(F(f, 0), 0), xy(F(f, 1), 0), xy(F(f, 2), 0)});
    box(f, 1) = std::max({xy(F(f, 0), 0), xy(F(f, 1), 0), xy(F(f, 2), 0)});
    box(f, 2) = std::min({xy(F(f, 0), 1), xy(F(f, 1), 1), xy(F(f, 2), 1)});
    box(f, 3) = std::max({xy(F(f, 0), 1), xy(F(f, 1), 1), xy(F(f, 2), 1)});
  }
  int most = 0;
  for (const Eigen::RowVector2d& p : probes) {
    int n = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (p[0] > box(f, 0) && p[0] < box(f, 1) && p[1] > box(f, 2) && p[1] < box(f, 3) && contains(f, p[0], p[1])) ++n;
    most = std::max(most, n);
  }
  return most;
}

/// The x, y of the `v` lines and the triangles of the `f` lines (1-based, `a/b` forms cut at the
/// slash) of an OBJ text.
inline void read_obj_triangles(const std::string& text, Eigen::MatrixXd& xy, Eigen::MatrixXi& F) {
  std::vector<double> v;
  std::vector<int> f;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "v") {
      double x = 0, y = 0;
      l >> x >> y;
      v.push_back(x);
      v.push_back(y);
    } else if (tag == "f") {
      for (int k = 0; k < 3; ++k) {
        std::string t;
        l >> t;
        f.push_back(std::stoi(t.substr(0, t.find('/'))) - 1);
      }
    }
  }
  xy = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(v.data(), static_cast<Eigen::Index>(v.size() / 2), 2);
  F = Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(f.data(), static_cast<Eigen::Index>(f.size() / 3), 3);
}

}  // namespace deform_test
