#include "mesh/mesh_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "core/error.hpp"

namespace deform {

namespace {

/// Union-find with path halving; the structure behind the component and loop counts.
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

std::string face_str(const Eigen::MatrixXi& F, long f) {
  return "(" + std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) + " " + std::to_string(F(f, 2)) + ")";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

double bbox_diagonal(const Eigen::MatrixXd& V) {
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(INFINITY), hi = -lo;
  bool any = false;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const Eigen::RowVector3d p = V.row(i);
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    any = true;
  }
  return any ? (hi - lo).norm() : 0.0;
}

bool repeats_index(const Eigen::MatrixXi& F, long f) {
  return F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2);
}

}  // namespace

double face_area(const TriMesh& m, long f) {
  const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

MeshReport check_mesh(const TriMesh& m, double zero_area_rel) {
  const Eigen::MatrixXd& V = m.V;
  const Eigen::MatrixXi& F = m.F;
  MeshReport r;
  r.vertices = V.rows();
  r.faces = F.rows();
  auto problem = [&](const std::string& s) {
    if (r.problems.size() < 20) r.problems.push_back(s);
    ++r.problem_count;
  };
  if (V.rows() > 0 && V.cols() != 3) {
    problem("vertices must be #V by 3, got " + std::to_string(V.cols()) + " columns");
    return r;
  }
  if (F.rows() > 0 && F.cols() != 3) {
    problem("faces must be #F by 3, got " + std::to_string(F.cols()) + " columns");
    return r;
  }
  const long nv = V.rows(), nf = F.rows();
  bool indices_ok = true;
  for (long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= nv) {
        problem("face " + std::to_string(f) + " refers to vertex " + std::to_string(F(f, k)) +
                "; the mesh has " + std::to_string(nv) + " vertices");
        indices_ok = false;
      }
  for (long i = 0; i < nv; ++i)
    if (!V.row(i).allFinite())
      problem("vertex " + std::to_string(i) + " has a non-finite coordinate (" + num(V(i, 0)) + " " +
              num(V(i, 1)) + " " + num(V(i, 2)) + ")");
  r.bbox_diagonal = bbox_diagonal(V);
  if (nf == 0) problem("has no faces");
  if (!indices_ok) return r;

  // Repeated indices and zero area: the faces whose cotangents are infinite.
  const double tol = zero_area_rel * r.bbox_diagonal * r.bbox_diagonal;
  std::vector<char> usable(nf, 1);
  r.min_face_area = nf ? INFINITY : 0.0;
  for (long f = 0; f < nf; ++f) {
    if (repeats_index(F, f)) {
      const int v = F(f, 0) == F(f, 1) || F(f, 0) == F(f, 2) ? F(f, 0) : F(f, 1);
      problem("face " + std::to_string(f) + " repeats vertex " + std::to_string(v) + " " + face_str(F, f));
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
      problem("face " + std::to_string(f) + " " + face_str(F, f) + " has zero area (" + num(a) +
              " <= " + num(zero_area_rel) + " x bbox diagonal^2 = " + num(tol) + ")");
  }

  // Edges: sort the 3 #F half-edges by their undirected key and look at each group.
  struct HalfEdge {
    uint64_t key;
    int face;
    bool forward;  // traversed from the smaller to the larger index
  };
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
      problem("edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is shared by " +
              std::to_string(count) + " faces (" + faces + "): non-manifold edge");
    } else if (he[i].forward == he[i + 1].forward) {
      problem("faces " + std::to_string(he[i].face) + " and " + std::to_string(he[i + 1].face) +
              " both traverse edge (" + std::to_string(a) + ", " + std::to_string(b) +
              ") in the same direction: inconsistent orientation");
    }
    i = j;
  }
  for (long v = 0; v < nv; ++v)
    if (on_boundary[v] && loops.find(v) == v) ++r.boundary_loops;

  // Components over all faces, and unreferenced vertices.
  UnionFind parts(nv);
  std::vector<char> used(nv, 0);
  for (long f = 0; f < nf; ++f) {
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

  // Non-manifold vertices: the faces around a vertex must form one fan, i.e. the link (the
  // opposite edges of its faces) must be connected. Two cones touching at their apex fail this.
  std::vector<int> start(nv + 1, 0);
  for (long f = 0; f < nf; ++f)
    if (usable[f])
      for (int k = 0; k < 3; ++k) ++start[F(f, k) + 1];
  for (long v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<int> incident(start[nv]);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (long f = 0; f < nf; ++f)
      if (usable[f])
        for (int k = 0; k < 3; ++k) incident[fill[F(f, k)]++] = static_cast<int>(f);
  }
  std::vector<int> nb, link;
  for (long v = 0; v < nv; ++v) {
    const int b = start[v], e = start[v + 1];
    if (e - b < 2) continue;
    nb.clear();
    auto local = [&](int u) {
      for (size_t i = 0; i < nb.size(); ++i)
        if (nb[i] == u) return static_cast<int>(i);
      nb.push_back(u);
      link.push_back(static_cast<int>(link.size()));
      return static_cast<int>(nb.size() - 1);
    };
    link.clear();
    auto root = [&](int x) {
      while (link[x] != x) x = link[x] = link[link[x]];
      return x;
    };
    for (int i = b; i < e; ++i) {
      const int f = incident[i];
      int o[2], n = 0;
      for (int k = 0; k < 3; ++k)
        if (F(f, k) != v) o[n++] = F(f, k);
      const int x = root(local(o[0])), y = root(local(o[1]));
      if (x != y) link[std::max(x, y)] = std::min(x, y);
    }
    int fans = 0;
    for (size_t i = 0; i < nb.size(); ++i)
      if (root(static_cast<int>(i)) == static_cast<int>(i)) ++fans;
    if (fans > 1)
      problem("vertex " + std::to_string(v) + " is non-manifold: its " + std::to_string(e - b) +
              " faces form " + std::to_string(fans) + " separate fans");
  }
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
  const double diag = bbox_diagonal(m.V);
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
