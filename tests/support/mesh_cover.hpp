#pragma once
// The brute-force oracle of "does a mapped triangulation cover some point twice": every pair of mapped
// triangles (near each other by their bounding boxes) is tested for overlapping interiors by the
// separating axis theorem. No boundary, no orientation argument: the second method against
// planar_job/boundary_crossings' image_overlaps.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace deform_test {

/// Whether the interiors of two triangles (3 by 2 corners each) overlap: for convex sets, disjoint
/// interiors <=> some edge normal of either separates them (their projections overlap by at most
/// `tol`). Sharing an edge or a vertex is not overlapping.
inline bool interiors_overlap(const Eigen::Matrix<double, 3, 2>& a, const Eigen::Matrix<double, 3, 2>& b, double tol) {
  for (const Eigen::Matrix<double, 3, 2>* t : {&a, &b})
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector2d e = t->row((k + 1) % 3) - t->row(k);
      const Eigen::Vector2d axis(-e[1], e[0]);
      if (axis.norm() == 0) return false;  // a degenerate triangle has no interior
      const Eigen::Vector3d pa = a * axis / axis.norm(), pb = b * axis / axis.norm();
      if (pa.maxCoeff() <= pb.minCoeff() + tol || pb.maxCoeff() <= pa.minCoeff() + tol) return false;
    }
  return true;
}

/// Whether some two mapped triangles have overlapping interiors (a point covered twice).
///
/// @param xy  #V by 2 mapped positions
/// @param F   #F by 3 triangles
inline bool covers_twice(const Eigen::MatrixXd& xy, const Eigen::MatrixXi& F) {
  const Eigen::Index m = F.rows();
  std::vector<Eigen::Matrix<double, 3, 2>> t(static_cast<size_t>(m));
  Eigen::MatrixXd box(m, 4);
  for (Eigen::Index f = 0; f < m; ++f) {
    for (int k = 0; k < 3; ++k) t[static_cast<size_t>(f)].row(k) = xy.row(F(f, k));
    box.row(f) << t[static_cast<size_t>(f)].col(0).minCoeff(), t[static_cast<size_t>(f)].col(0).maxCoeff(),
        t[static_cast<size_t>(f)].col(1).minCoeff(), t[static_cast<size_t>(f)].col(1).maxCoeff();
  }
  const double tol = 1e-9 * (xy.colwise().maxCoeff() - xy.colwise().minCoeff()).norm();
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = i + 1; j < m; ++j) {
      if (box(i, 1) <= box(j, 0) || box(j, 1) <= box(i, 0) || box(i, 3) <= box(j, 2) || box(j, 3) <= box(i, 2)) continue;
      if (interiors_overlap(t[static_cast<size_t>(i)], t[static_cast<size_t>(j)], tol)) return true;
    }
  return false;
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
