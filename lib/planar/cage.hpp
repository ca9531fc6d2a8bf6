#pragma once
// The cage of a planar deformation: a simple polygon z_1..z_n, counter-clockwise (thesis 3.2.1,
// DESIGN.md section 1 "Planar"). Every coordinate of this module is defined relative to one.
#include <Eigen/Core>
#include <string>

namespace deform {

/// A validated simple polygon, counter-clockwise.
struct Cage {
  Eigen::VectorXcd z;          ///< n >= 3 vertices, counter-clockwise
  bool was_clockwise = false;  ///< the input was clockwise and has been reversed
};

/// Validate and orient a cage.
///
/// Refuses fewer than 3 vertices, NaN or infinite coordinates, repeated vertices, zero-length
/// edges, zero area (all vertices collinear) and self-intersection (edges crossing, touching or
/// folding back onto their neighbour). Indices in the messages are 0-based positions in `points`
/// (the input order, before any reversal). Coincidence tests use a tolerance of 1e-12 times the
/// bounding-box diagonal.
///
/// @param points       n input vertices, either orientation
/// @param source_name  file (or job path) the points came from, for the messages
/// @return             the cage, counter-clockwise; reversed (z_k = points_{n-1-k}) if clockwise
/// @throws InputError(source_name, ...) naming the offending vertices or edges
Cage make_cage(const Eigen::VectorXcd& points, const std::string& source_name);

/// Apply the cage's orientation to a vertex list in input order (a keyframe target cage, per-vertex
/// data given against the input): reversed exactly as make_cage reversed the source.
///
/// @param cage    the source cage
/// @param values  n values in the input order of the source
/// @return        n values in the cage's (counter-clockwise) order
/// @throws InputError("", ...) if values.size() != n
Eigen::VectorXcd orient_like(const Cage& cage, const Eigen::VectorXcd& values);

/// Position in cage.z of the input vertex `input_index` (identity unless the input was clockwise).
int cage_index(const Cage& cage, int input_index);

/// Bounding-box diagonal of the cage: the length scale of every tolerance in this module.
double cage_scale(const Cage& cage);

/// Signed area of a polygon (positive when counter-clockwise), shoelace formula.
double signed_area(const Eigen::VectorXcd& z);

/// Inside test by winding number: true for points strictly inside or within 1e-12 * cage_scale of
/// the boundary.
///
/// @param points  m points
/// @return        m flags
Eigen::Array<bool, Eigen::Dynamic, 1> inside_cage(const Cage& cage, const Eigen::VectorXcd& points);

}  // namespace deform
