#pragma once
// Closest point on a triangle mesh: an axis-aligned bounding-box tree over the faces, for the
// point-to-surface distances of the Hausdorff figure in `deform diff`.
#include <Eigen/Core>
#include <vector>

namespace deform {

/// Exact closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5:
/// Voronoi regions of the vertices, edges and face). Degenerate triangles give the closest point on
/// their longest edge region, never NaN.
///
/// @param p        query point
/// @param a, b, c  triangle corners
/// @return         the closest point
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// AABB tree over the triangles of a mesh; faces with a non-finite corner are left out. The tree
/// keeps references to V and F: they must outlive it.
class TriangleTree {
 public:
  /// @param V  #V by 3 positions
  /// @param F  #F by 3 indices
  TriangleTree(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

  /// Squared distance from p to the nearest triangle, +inf if the tree is empty.
  ///
  /// @param p     query point
  /// @param face  out, optional: index of the nearest face
  double squared_distance(const Eigen::Vector3d& p, long* face = nullptr) const;

  bool empty() const { return nodes_.empty(); }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  // children; -1 for a leaf
    int begin = 0, end = 0;     // leaf: range in order_
  };
  int build(int begin, int end);
  const Eigen::MatrixXd& V_;
  const Eigen::MatrixXi& F_;
  std::vector<int> order_;  // face indices, grouped by leaf
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<Node> nodes_;
};

}  // namespace deform
