#include "diff/mesh_diff.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "core/constants.hpp"
#include "core/parallel.hpp"
#include "diff/triangle_tree.hpp"
#include "mesh/bounding_box.hpp"

namespace deform {

double one_sided_distance(const TriMesh& from, const TriMesh& to) {
  const TriangleTree tree(to.V, to.F);
  const long n = from.V.rows();
  // each chunk writes its own slots; the max is taken serially afterwards: thread-count independent
  std::vector<double> d2(n, 0.0);
  parallel_for(n, 512, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      const Eigen::Vector3d p = from.V.row(i);
      d2[i] = p.allFinite() ? tree.squared_distance(p) : 0.0;
    }
  });
  double best = 0;
  for (double v : d2) best = std::max(best, v);
  return std::sqrt(best);
}

namespace {

long count_nonfinite(const Eigen::MatrixXd& V) {
  long n = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) n += !V.row(i).allFinite();
  return n;
}

/// Unit normal of face f, or zero if the face has no area (or a non-finite corner).
Eigen::Vector3d face_normal(const TriMesh& m, long f) {
  const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double l = n.norm();
  return (l > 0 && std::isfinite(l)) ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero();
}

bool valid_indices(const TriMesh& m) {
  return m.F.size() == 0 || (m.F.minCoeff() >= 0 && m.F.maxCoeff() < m.V.rows());
}

/// Per-vertex displacement figures of two meshes with the same counts: mean, rms, max (and where),
/// the vertices over the warn and fail distances (a non-finite vertex counts as over both).
void vertex_errors(const TriMesh& a, const TriMesh& b, double warn, double fail, MeshDiff& d) {
  double sum = 0, sum2 = 0;
  long n = 0;
  for (Eigen::Index i = 0; i < a.V.rows(); ++i) {
    if (!a.V.row(i).allFinite() || !b.V.row(i).allFinite()) {
      ++d.over_warn;
      ++d.over_fail;
      continue;
    }
    const double e = (b.V.row(i) - a.V.row(i)).norm();
    d.over_warn += e > warn;
    d.over_fail += e > fail;
    sum += e;
    sum2 += e * e;
    ++n;
    if (e > d.max) {
      d.max = e;
      d.worst_vertex = i;
    }
  }
  d.mean = n ? sum / n : 0.0;
  d.rms = n ? std::sqrt(sum2 / n) : 0.0;
  d.max_rel_bbox = d.bbox_diagonal > 0 ? d.max / d.bbox_diagonal : (d.max > 0 ? INFINITY : 0.0);
}

/// The largest angle between corresponding face normals of two meshes with the same faces, in
/// degrees (faces without a normal on either side skipped), and where.
void normal_deviation(const TriMesh& a, const TriMesh& b, MeshDiff& d) {
  double worst = 0;  // compare cosines via atan2 of |n_a x n_b| and n_a . n_b: accurate near 0
  for (Eigen::Index f = 0; f < a.F.rows(); ++f) {
    const Eigen::Vector3d na = face_normal(a, f), nb = face_normal(b, f);
    if (na.isZero(0) || nb.isZero(0)) continue;
    const double ang = std::atan2(na.cross(nb).norm(), na.dot(nb));
    if (ang > worst) {
      worst = ang;
      d.worst_face = f;
    }
  }
  d.normal_deviation_deg = worst * 180.0 / kPi;
}

}  // namespace

MeshDiff diff_meshes(const TriMesh& a, const TriMesh& b, double warn, double fail) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MeshDiff d;
  d.vertices_a = a.V.rows();
  d.vertices_b = b.V.rows();
  d.faces_a = a.F.rows();
  d.faces_b = b.F.rows();
  d.counts_equal = d.vertices_a == d.vertices_b && d.faces_a == d.faces_b;
  d.topology_equal = d.counts_equal && a.F == b.F;
  d.nan_count = count_nonfinite(a.V) + count_nonfinite(b.V);
  d.bbox_diagonal = bounding_box_diagonal(a.V);
  if (d.counts_equal)
    vertex_errors(a, b, warn, fail, d);
  else
    d.max = d.mean = d.rms = d.max_rel_bbox = nan;
  // Without faces on either side there is no surface to measure to (the tree's distance is inf).
  if (valid_indices(a) && valid_indices(b) && a.F.rows() > 0 && b.F.rows() > 0) {
    d.hausdorff = std::max(one_sided_distance(a, b), one_sided_distance(b, a));
  } else {
    d.hausdorff = nan;
  }
  if (d.topology_equal)
    normal_deviation(a, b, d);
  else
    d.normal_deviation_deg = nan;
  return d;
}

}  // namespace deform
