#include "planar/cage.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace deform {
namespace {

double cross(std::complex<double> a, std::complex<double> b) { return a.real() * b.imag() - a.imag() * b.real(); }
double dot(std::complex<double> a, std::complex<double> b) { return a.real() * b.real() + a.imag() * b.imag(); }

/// Distance from p to the closed segment [a, b].
double point_segment_distance(std::complex<double> p, std::complex<double> a, std::complex<double> b) {
  const std::complex<double> d = b - a;
  const double len2 = std::norm(d);
  double t = len2 > 0 ? dot(p - a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::abs(p - (a + t * d));
}

/// True if the closed segments [a, b] and [c, d] cross or come within tol of each other.
bool segments_meet(std::complex<double> a, std::complex<double> b, std::complex<double> c,
                   std::complex<double> d, double tol) {
  const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
  const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return true;  // proper crossing
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)}) <= tol;
}

std::string fmt_point(std::complex<double> p) {
  std::ostringstream s;
  s.precision(10);
  s << "(" << p.real() << ", " << p.imag() << ")";
  return s.str();
}

double bbox_diagonal(const Eigen::VectorXcd& z) {
  const double x0 = z.real().minCoeff(), x1 = z.real().maxCoeff();
  const double y0 = z.imag().minCoeff(), y1 = z.imag().maxCoeff();
  return std::hypot(x1 - x0, y1 - y0);
}

[[noreturn]] void refuse_cage(const std::string& source_name, const std::string& msg) {
  throw InputError(source_name, "cage: " + msg);
}

/// Refuses an edge of length <= tol (vertices j and j + 1 coincide).
void check_edge_lengths(const Eigen::VectorXcd& points, double tol, const std::string& source_name) {
  const long n = points.size();
  for (long j = 0; j < n; ++j) {
    const long k = (j + 1) % n;
    if (std::abs(points[k] - points[j]) <= tol)
      refuse_cage(source_name, "edge " + std::to_string(j) + "-" + std::to_string(k) + " has zero length (vertices " +
                                   std::to_string(j) + " and " + std::to_string(k) + " coincide at " +
                                   fmt_point(points[j]) + ")");
  }
}

/// Refuses two non-adjacent vertices within tol of each other, naming the smallest such pair (i, j).
void check_repeated_vertices(const Eigen::VectorXcd& points, double tol, const std::string& source_name) {
  // Pair checks by a sweep along x (candidates overlap in x within tol), not all n^2 pairs, which
  // are slow on large silhouette cages (docs/PERFORMANCE_HISTORY.md, "Cage checks"). The smallest
  // offending pair is reported, as
  // the all-pairs loop did.
  const long n = points.size();
  std::vector<long> by_x(static_cast<size_t>(n));
  for (long j = 0; j < n; ++j) by_x[static_cast<size_t>(j)] = j;
  std::sort(by_x.begin(), by_x.end(), [&](long a, long b) { return points[a].real() < points[b].real(); });
  std::pair<long, long> repeated{n, n};
  for (size_t a = 0; a < by_x.size(); ++a)
    for (size_t b = a + 1; b < by_x.size() && points[by_x[b]].real() - points[by_x[a]].real() <= tol; ++b) {
      const long i = std::min(by_x[a], by_x[b]), j = std::max(by_x[a], by_x[b]);
      if (j - i >= 2 && std::abs(points[i] - points[j]) <= tol) repeated = std::min(repeated, {i, j});
    }
  if (repeated.first < n)
    refuse_cage(source_name, "vertices " + std::to_string(repeated.first) + " and " + std::to_string(repeated.second) +
                                 " are repeated at " + fmt_point(points[repeated.first]));
}

/// Whether every vertex lies within tol of one line (the line through vertex 0 and the vertex farthest
/// from it). Zero signed area alone does not say so: a symmetric bow-tie's two loops cancel.
bool vertices_collinear(const Eigen::VectorXcd& points, double tol) {
  Eigen::Index far = 0;
  (points.array() - points[0]).abs().maxCoeff(&far);
  const std::complex<double> d = points[far] - points[0];
  if (std::abs(d) <= tol) return true;
  for (Eigen::Index j = 0; j < points.size(); ++j)
    if (std::abs(cross(points[j] - points[0], d)) > tol * std::abs(d)) return false;
  return true;
}

/// Adjacent edges meet at their shared vertex; they are bad only if the second folds back onto the
/// first (collinear, opposite directions), which makes the polygon overlap itself.
void check_fold_backs(const Eigen::VectorXcd& points, const std::string& source_name) {
  const long n = points.size();
  for (long j = 0; j < n; ++j) {
    const long p = (j + n - 1) % n, q = (j + 1) % n;
    const auto u = points[j] - points[p], v = points[q] - points[j];
    if (std::abs(cross(u, v)) <= 1e-12 * std::abs(u) * std::abs(v) && dot(u, v) < 0)
      refuse_cage(source_name, "edges " + std::to_string(p) + "-" + std::to_string(j) + " and " + std::to_string(j) +
                                   "-" + std::to_string(q) + " fold back onto each other at vertex " + std::to_string(j));
  }
}

/// Refuses two non-adjacent edges that cross or come within tol, naming the smallest such pair.
void check_crossings(const Eigen::VectorXcd& points, double tol, const std::string& source_name) {
  const long n = points.size();
  // Edges by the left end of their x extent; only edges whose x extents overlap (within tol) can meet.
  auto lo_x = [&](long e) { return std::min(points[e].real(), points[(e + 1) % n].real()); };
  auto hi_x = [&](long e) { return std::max(points[e].real(), points[(e + 1) % n].real()); };
  std::vector<long> edges(static_cast<size_t>(n));
  for (long e = 0; e < n; ++e) edges[static_cast<size_t>(e)] = e;
  std::sort(edges.begin(), edges.end(), [&](long a, long b) { return lo_x(a) < lo_x(b); });
  std::pair<long, long> crossing{n, n};
  for (size_t a = 0; a < edges.size(); ++a)
    for (size_t b = a + 1; b < edges.size() && lo_x(edges[b]) <= hi_x(edges[a]) + tol; ++b) {
      const long i = std::min(edges[a], edges[b]), j = std::max(edges[a], edges[b]);
      if (j - i < 2 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a vertex
      const long i1 = (i + 1) % n, j1 = (j + 1) % n;
      if (std::max(points[i].imag(), points[i1].imag()) + tol < std::min(points[j].imag(), points[j1].imag()) ||
          std::max(points[j].imag(), points[j1].imag()) + tol < std::min(points[i].imag(), points[i1].imag()))
        continue;
      if (segments_meet(points[i], points[i1], points[j], points[j1], tol)) crossing = std::min(crossing, {i, j});
    }
  if (crossing.first < n) {
    const long i = crossing.first, j = crossing.second;
    refuse_cage(source_name, "is self-intersecting: edge " + std::to_string(i) + "-" + std::to_string((i + 1) % n) +
                                 " meets edge " + std::to_string(j) + "-" + std::to_string((j + 1) % n));
  }
}

}  // namespace

double signed_area(const Eigen::VectorXcd& z) {
  const long n = z.size();
  double a = 0;
  for (long j = 0; j < n; ++j) a += cross(z[j], z[(j + 1) % n]);
  return 0.5 * a;
}

double cage_scale(const Cage& cage) { return bbox_diagonal(cage.z); }

Cage make_cage(const Eigen::VectorXcd& points, const std::string& source_name) {
  const long n = points.size();
  if (n < 3) refuse_cage(source_name, "has " + std::to_string(n) + " vertices; a cage needs at least 3");
  for (long j = 0; j < n; ++j)
    if (!std::isfinite(points[j].real()) || !std::isfinite(points[j].imag()))
      refuse_cage(source_name, "vertex " + std::to_string(j) + " is not a finite number (NaN or infinite)");
  const double tol = 1e-12 * bbox_diagonal(points);
  // Zero-length edges first: they are the common case of a repeated vertex and name the edge.
  check_edge_lengths(points, tol, source_name);
  check_repeated_vertices(points, tol, source_name);
  const double area = signed_area(points);
  const double diag = tol / 1e-12;
  const bool no_area = std::abs(area) <= 1e-12 * diag * diag;
  if (no_area && vertices_collinear(points, tol)) refuse_cage(source_name, "has zero area (its vertices are collinear)");
  check_fold_backs(points, source_name);
  check_crossings(points, tol, source_name);
  // not reached by a polygon whose loops cancel (a symmetric bow-tie): its edges cross
  if (no_area) refuse_cage(source_name, "has zero signed area");
  Cage cage;
  cage.was_clockwise = area < 0;
  cage.z = cage.was_clockwise ? Eigen::VectorXcd(points.reverse()) : points;
  return cage;
}

void refuse_cage_point(long index, std::complex<double> z, const std::string& why) {
  std::ostringstream s;
  s.precision(10);
  s << "point " << index << " at (" << z.real() << ", " << z.imag() << ") " << why;
  throw InputError("", s.str());
}

Eigen::VectorXcd orient_like(const Cage& cage, const Eigen::VectorXcd& values) {
  if (values.size() != cage.z.size())
    throw InternalError("orient_like", "has " + std::to_string(values.size()) + " vertices; the source cage has " +
                                           std::to_string(cage.z.size()));
  return cage.was_clockwise ? Eigen::VectorXcd(values.reverse()) : values;
}

int cage_index(const Cage& cage, int input_index) {
  return cage.was_clockwise ? static_cast<int>(cage.z.size()) - 1 - input_index : input_index;
}

Eigen::Array<bool, Eigen::Dynamic, 1> inside_cage(const Cage& cage, const Eigen::VectorXcd& points) {
  const long n = cage.z.size();
  const double tol = 1e-12 * cage_scale(cage);
  Eigen::Array<bool, Eigen::Dynamic, 1> in(points.size());
  for (long i = 0; i < points.size(); ++i) {
    const auto p = points[i];
    bool inside = false, on_boundary = false;
    for (long j = 0; j < n && !on_boundary; ++j) {
      const auto a = cage.z[j], b = cage.z[(j + 1) % n];
      if (point_segment_distance(p, a, b) <= tol) on_boundary = true;
      // crossing number: edges straddling the horizontal line through p, crossed right of p
      if ((a.imag() > p.imag()) != (b.imag() > p.imag())) {
        const double x = a.real() + (p.imag() - a.imag()) * (b.real() - a.real()) / (b.imag() - a.imag());
        if (x > p.real()) inside = !inside;
      }
    }
    in[i] = inside || on_boundary;
  }
  return in;
}

double boundary_distance(const Cage& cage, std::complex<double> z) {
  const long n = cage.z.size();
  double dist = 1e300;
  for (long j = 0; j < n; ++j) {
    const std::complex<double> a = cage.z[j], e = cage.z[(j + 1) % n] - a;
    const double t = std::clamp(std::real((z - a) / e), 0.0, 1.0);
    dist = std::min(dist, std::abs(z - (a + t * e)));
  }
  return dist;
}

bool strictly_inside(const Cage& cage, std::complex<double> z) {
  if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) return false;
  Eigen::VectorXcd one(1);
  one[0] = z;
  if (!inside_cage(cage, one)[0]) return false;
  return boundary_distance(cage, z) > 1e-9 * cage_scale(cage);
}

double turning_angle(const Eigen::VectorXcd& z, long v) {
  const long n = z.size();
  const std::complex<double> in = z[v] - z[(v + n - 1) % n], out = z[(v + 1) % n] - z[v];
  return std::arg(out / in);
}

double interior_angle(const Eigen::VectorXcd& z, long v) { return kPi - turning_angle(z, v); }

}  // namespace deform
