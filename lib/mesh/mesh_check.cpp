#include "mesh/mesh_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#include "mesh/bounding_box.hpp"
#include "mesh/union_find.hpp"

namespace deform {

namespace {

std::string face_str(const Eigen::MatrixXi& F, long f) {
  return "(" + std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) + " " + std::to_string(F(f, 2)) + ")";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

bool repeats_index(const Eigen::MatrixXi& F, long f) {
  return F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2);
}

/// Records one reason to refuse: the first 20 as text, every one counted.
void add_problem(MeshReport& r, const std::string& s) {
  if (r.problems.size() < 20) r.problems.push_back(s);
  ++r.problem_count;
}

/// V and F must have 3 columns (when they have rows): nothing else can be checked otherwise.
bool has_three_columns(const TriMesh& m, MeshReport& r) {
  if (m.V.rows() > 0 && m.V.cols() != 3) {
    add_problem(r, "vertices must be #V by 3, got " + std::to_string(m.V.cols()) + " columns");
    return false;
  }
  if (m.F.rows() > 0 && m.F.cols() != 3) {
    add_problem(r, "faces must be #F by 3, got " + std::to_string(m.F.cols()) + " columns");
    return false;
  }
  return true;
}

/// Index range and finite coordinates; false if a face refers to a vertex that does not exist.
bool check_indices_and_coordinates(const TriMesh& m, MeshReport& r) {
  const Eigen::MatrixXd& V = m.V;
  const Eigen::MatrixXi& F = m.F;
  const long nv = V.rows(), nf = F.rows();
  bool indices_ok = true;
  for (long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= nv) {
        add_problem(r, "face " + std::to_string(f) + " refers to vertex " + std::to_string(F(f, k)) +
                           "; the mesh has " + std::to_string(nv) + " vertices");
        indices_ok = false;
      }
  for (long i = 0; i < nv; ++i)
    if (!V.row(i).allFinite())
      add_problem(r, "vertex " + std::to_string(i) + " has a non-finite coordinate (" + num(V(i, 0)) + " " +
                         num(V(i, 1)) + " " + num(V(i, 2)) + ")");
  return indices_ok;
}

/// Repeated indices and zero area: the faces whose cotangents are infinite. Fills the smallest
/// face; returns #F flags, 0 for a face with a repeated index (left out of the edge checks).
std::vector<char> check_face_areas(const TriMesh& m, double zero_area_rel, MeshReport& r) {
  const Eigen::MatrixXi& F = m.F;
  const long nf = F.rows();
  const double tol = zero_area_rel * r.bbox_diagonal * r.bbox_diagonal;
  std::vector<char> usable(nf, 1);
  r.min_face_area = nf ? INFINITY : 0.0;
  for (long f = 0; f < nf; ++f) {
    if (repeats_index(F, f)) {
      const int v = F(f, 0) == F(f, 1) || F(f, 0) == F(f, 2) ? F(f, 0) : F(f, 1);
      add_problem(r, "face " + std::to_string(f) + " repeats vertex " + std::to_string(v) + " " + face_str(F, f));
      usable[f] = 0;
      r.min_face_area = 0;
      r.smallest_face = f;
      continue;
    }
    const double a = face_area(m, f);
    if (a < r.min_face_area) {
      r.min_face_area = a;
      r.smallest_face = f;
    }
    if (a <= tol)  // NaN areas are not degenerate here: the NaN vertex is already reported
      add_problem(r, "face " + std::to_string(f) + " " + face_str(F, f) + " has zero area (" + num(a) +
                         " <= " + num(zero_area_rel) + " x bbox diagonal^2 = " + num(tol) + ")");
  }
  return usable;
}

/// One of the 3 #F half-edges, keyed by its undirected edge.
struct HalfEdge {
  uint64_t key;  // smaller index << 32 | larger index
  int face;
  bool forward;  // traversed from the smaller to the larger index
};

/// The usable faces' half-edges sorted by edge, then face: each edge's group is contiguous.
std::vector<HalfEdge> sorted_half_edges(const Eigen::MatrixXi& F, const std::vector<char>& usable) {
  const long nf = F.rows();
  std::vector<HalfEdge> he;
  he.reserve(3 * nf);
  for (long f = 0; f < nf; ++f) {
    if (!usable[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = F(f, k), b = F(f, (k + 1) % 3);
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      he.push_back({key, static_cast<int>(f), a < b});
    }
  }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key < y.key || (x.key == y.key && x.face < y.face);
  });
  return he;
}

/// Each edge's faces: one is a boundary edge (chained into loops), more than two a non-manifold
/// edge, two traversing it the same way an inconsistent orientation.
void check_edges(const Eigen::MatrixXi& F, const std::vector<char>& usable, long nv, MeshReport& r) {
  const std::vector<HalfEdge> he = sorted_half_edges(F, usable);
  UnionFind loops(nv);
  std::vector<char> on_boundary(nv, 0);
  for (size_t i = 0; i < he.size();) {
    size_t j = i;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    const int a = static_cast<int>(he[i].key >> 32), b = static_cast<int>(he[i].key & 0xffffffffu);
    const size_t count = j - i;
    if (count == 1) {
      ++r.boundary_edges;
      loops.unite(a, b);
      on_boundary[a] = on_boundary[b] = 1;
    } else if (count > 2) {
      std::string faces;
      for (size_t k = i; k < j && k < i + 5; ++k) faces += (k > i ? ", " : "") + std::to_string(he[k].face);
      if (count > 5) faces += ", ...";
      add_problem(r, "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is shared by " +
                         std::to_string(count) + " faces (" + faces + "): non-manifold edge");
    } else if (he[i].forward == he[i + 1].forward) {
      add_problem(r, "faces " + std::to_string(he[i].face) + " and " + std::to_string(he[i + 1].face) +
                         " both traverse edge (" + std::to_string(a) + ", " + std::to_string(b) +
                         ") in the same direction: inconsistent orientation");
    }
    i = j;
  }
  for (long v = 0; v < nv; ++v)
    if (on_boundary[v] && loops.find(v) == v) ++r.boundary_loops;
}

/// Components over all faces, and unreferenced vertices.
void count_components(const Eigen::MatrixXi& F, long nv, MeshReport& r) {
  UnionFind parts(nv);
  std::vector<char> used(nv, 0);
  for (long f = 0; f < F.rows(); ++f) {
    parts.unite(F(f, 0), F(f, 1));
    parts.unite(F(f, 0), F(f, 2));
    used[F(f, 0)] = used[F(f, 1)] = used[F(f, 2)] = 1;
  }
  for (long v = 0; v < nv; ++v) {
    if (!used[v])
      ++r.unreferenced_vertices;
    else if (parts.find(v) == v)
      ++r.components;
  }
}

/// The usable faces around each vertex (compressed: start has nv+1 entries).
void incident_faces(const Eigen::MatrixXi& F, const std::vector<char>& usable, long nv, std::vector<int>& start,
                    std::vector<int>& incident) {
  const long nf = F.rows();
  start.assign(nv + 1, 0);
  for (long f = 0; f < nf; ++f)
    if (usable[f])
      for (int k = 0; k < 3; ++k) ++start[F(f, k) + 1];
  for (long v = 0; v < nv; ++v) start[v + 1] += start[v];
  incident.resize(start[nv]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (long f = 0; f < nf; ++f)
    if (usable[f])
      for (int k = 0; k < 3; ++k) incident[fill[F(f, k)]++] = static_cast<int>(f);
}

/// Non-manifold vertices: the faces around a vertex must form one fan, i.e. the link (the
/// opposite edges of its faces) must be connected. Two cones touching at their apex fail this.
void check_vertex_fans(const Eigen::MatrixXi& F, const std::vector<char>& usable, long nv, MeshReport& r) {
  std::vector<int> start, incident;
  incident_faces(F, usable, nv, start, incident);
  std::vector<int> nb;  // the link's vertices, in the order met; link element i is nb[i]
  UnionFind link;
  for (long v = 0; v < nv; ++v) {
    const int b = start[v], e = start[v + 1];
    if (e - b < 2) continue;
    nb.clear();
    link.clear();
    auto local = [&](int u) {
      for (size_t i = 0; i < nb.size(); ++i)
        if (nb[i] == u) return static_cast<int>(i);
      nb.push_back(u);
      return link.add();
    };
    for (int i = b; i < e; ++i) {
      const int f = incident[i];
      int o[2], n = 0;
      for (int k = 0; k < 3; ++k)
        if (F(f, k) != v) o[n++] = F(f, k);
      const int x = local(o[0]);
      const int y = local(o[1]);
      link.unite(x, y);
    }
    int fans = 0;
    for (size_t i = 0; i < nb.size(); ++i)
      if (link.find(static_cast<int>(i)) == static_cast<int>(i)) ++fans;
    if (fans > 1)
      add_problem(r, "vertex " + std::to_string(v) + " is non-manifold: its " + std::to_string(e - b) + " faces form " +
                         std::to_string(fans) + " separate fans");
  }
}

}  // namespace

double face_area(const TriMesh& m, long f) {
  const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

MeshReport check_mesh(const TriMesh& m, double zero_area_rel) {
  MeshReport r;
  r.vertices = m.V.rows();
  r.faces = m.F.rows();
  if (!has_three_columns(m, r)) return r;
  const bool indices_ok = check_indices_and_coordinates(m, r);
  r.bbox_diagonal = bounding_box_diagonal(m.V);
  if (r.faces == 0) add_problem(r, "has no faces");
  if (!indices_ok) return r;
  const std::vector<char> usable = check_face_areas(m, zero_area_rel, r);
  check_edges(m.F, usable, r.vertices, r);
  count_components(m.F, r.vertices, r);
  check_vertex_fans(m.F, usable, r.vertices, r);
  return r;
}

void throw_if_invalid(const MeshReport& report, const std::string& file) {
  if (report.ok()) return;
  std::string msg = report.problems.empty() ? std::string("invalid mesh") : report.problems.front();
  if (report.problem_count > 1)
    msg += " (and " + std::to_string(report.problem_count - 1) + " more problem" +
           (report.problem_count > 2 ? "s" : "") + ")";
  throw InputError(file, msg);
}

MeshRepair repair_mesh(TriMesh& m, double zero_area_rel) {
  MeshRepair rep;
  const long nv = m.V.rows(), nf = m.F.rows();
  const double diag = bounding_box_diagonal(m.V);
  const double tol = zero_area_rel * diag * diag;
  auto in_range = [&](long f) {
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) < 0 || m.F(f, k) >= nv) return false;
    return true;
  };
  Eigen::MatrixXi F(nf, 3);
  long kept = 0;
  for (long f = 0; f < nf; ++f) {
    // out-of-range faces are kept so that check_mesh still refuses them
    if (in_range(f) && (repeats_index(m.F, f) || face_area(m, f) <= tol)) {
      ++rep.removed_faces;
      continue;
    }
    F.row(kept++) = m.F.row(f);
  }
  F.conservativeResize(kept, 3);
  std::vector<int> new_index(nv, -1);
  for (long f = 0; f < kept; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) >= 0 && F(f, k) < nv) new_index[F(f, k)] = 0;
  int n = 0;
  for (long v = 0; v < nv; ++v)
    if (new_index[v] == 0) new_index[v] = n++;
  rep.removed_vertices = nv - n;
  rep.kept_vertices.resize(n);
  Eigen::MatrixXd V(n, 3);
  for (long v = 0; v < nv; ++v)
    if (new_index[v] >= 0) {
      rep.kept_vertices(new_index[v]) = static_cast<int>(v);
      V.row(new_index[v]) = m.V.row(v);
    }
  for (long f = 0; f < kept; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) >= 0 && F(f, k) < nv) F(f, k) = new_index[F(f, k)];
  m.V = std::move(V);
  m.F = std::move(F);
  return rep;
}

}  // namespace deform
