#pragma once
// Joint handles H_k (thesis section 2.3.1): the vertices that follow bone k rigidly.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace deform {

/// A geometric handle selector: every vertex inside the shape belongs to `bone`'s handle.
struct HandleSelector {
  enum class Shape { kSphere, kBox };
  Shape shape = Shape::kSphere;
  int bone = 0;                                     ///< 0-based bone index
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< sphere centre
  double radius = 0;                                ///< sphere radius
  Eigen::Vector3d min = Eigen::Vector3d::Zero();     ///< box lower corner
  Eigen::Vector3d max = Eigen::Vector3d::Zero();     ///< box upper corner
};

/// Handles from a per-vertex DMAT column (FORMAT.md): the bone index or -1 for a free vertex.
///
/// @param values    #V by 1 (or 1 by #V) numbers, each an integer in [-1, bones)
/// @param vertices  #V expected vertex count
/// @param bones     #B bone count
/// @param source    name used in error messages (the handles file), may be empty
/// @return          #V bone indices, -1 for a free vertex
/// @throws InputError for a wrong count, a non-integer value, a bone index out of range
Eigen::VectorXi handles_from_values(const Eigen::MatrixXd& values, int vertices, int bones,
                                    const std::string& source = {});

/// Handles from geometric selectors. Selectors are applied in order; a vertex inside two selectors
/// of DIFFERENT bones is an error (handles must be disjoint, section 2.3.1).
///
/// @param V          #V by 3 rest vertex positions
/// @param selectors  selectors, each naming a bone in [0, bones)
/// @param bones      #B bone count
/// @param source     name used in error messages, may be empty
/// @return           #V bone indices, -1 for a free vertex
/// @throws InputError for a bone out of range, a non-positive radius, an empty box, overlapping
///         handles of different bones, or a selector that catches no vertex
Eigen::VectorXi handles_from_selectors(const Eigen::MatrixXd& V, const std::vector<HandleSelector>& selectors,
                                       int bones, const std::string& source = {});

}  // namespace deform
