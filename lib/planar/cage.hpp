#pragma once
// The cage of a planar deformation: a simple polygon z_1..z_n, counter-clockwise (thesis 3.2.1,
// docs/DESIGN.md section 1 "Planar"). Every coordinate of this module is defined relative to one.
#include <Eigen/Core>
#include <complex>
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
/// @throws InternalError if values.size() != n (callers check a keyframe's vertex count, naming its
///         job field, before they orient it)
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

/// Refuse a shape point the cage's coordinates cannot serve (outside the cage, at a vertex where a
/// derivative is singular): the points are the user's shape, given without a file name here.
///
/// @param index  the point's position in the points passed
/// @param z      the point
/// @param why    what is wrong, e.g. "lies outside the cage"
/// @throws InputError("", "point INDEX at (x, y) WHY"), always
[[noreturn]] void refuse_cage_point(long index, std::complex<double> z, const std::string& why);

/// Distance from z to the cage's boundary: the smallest distance to one of its n closed edges.
///
/// @param cage  n vertices, counter-clockwise
/// @param z     a finite point, inside the cage or not
double boundary_distance(const Cage& cage, std::complex<double> z);

/// True if z is finite, inside the cage (inside_cage) and farther than 1e-9 * cage_scale from its
/// boundary: where a map's centre or anchor point may sit (a point on the boundary, within the
/// inside test's 1e-12 tolerance, has no interior neighbourhood for f'(z) > 0 or f(z) = 0).
///
/// @param cage  n vertices, counter-clockwise
/// @param z     the point
bool strictly_inside(const Cage& cage, std::complex<double> z);

/// Turning (exterior) angle at vertex v of a closed polygon: arg(out / in), in (-pi, pi], of the
/// incoming edge in = z_v - z_{v-1} and the outgoing edge out = z_{v+1} - z_v (indices mod n);
/// positive where a counter-clockwise polygon turns left (a convex corner).
///
/// @param z  n >= 3 polygon vertices (a cage's z, or a refined cage's), no zero-length edge
/// @param v  vertex index in [0, n)
double turning_angle(const Eigen::VectorXcd& z, long v);

/// Interior angle at vertex v of a counter-clockwise polygon: pi - turning_angle(z, v), in [0, 2 pi)
/// (pi at a straight vertex, below pi at a convex corner, above at a reflex one; thesis 4.3.1).
///
/// @param z  n >= 3 polygon vertices, counter-clockwise, no zero-length edge
/// @param v  vertex index in [0, n)
double interior_angle(const Eigen::VectorXcd& z, long v);

}  // namespace deform
