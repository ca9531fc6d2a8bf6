#pragma once
// Mesh comparison figures of `deform diff` (docs/DESIGN.md section 5).
#include <Eigen/Core>

#include "mesh/tri_mesh.hpp"

namespace deform {

/// How mesh B differs from mesh A. Figures that need a vertex (or face) correspondence are NaN
/// when the counts (or the faces) differ.
struct MeshDiff {
  long vertices_a = 0, vertices_b = 0, faces_a = 0, faces_b = 0;
  bool counts_equal = false;    ///< same #V and #F
  bool topology_equal = false;  ///< counts equal and F identical, row by row
  long nan_count = 0;           ///< vertices of A or B with a NaN or infinite coordinate
  // per-vertex displacement |b_i - a_i| over the vertices finite in both (counts equal only)
  double max = 0;            ///< largest displacement
  double mean = 0;           ///< mean displacement
  double rms = 0;            ///< root mean square displacement
  double max_rel_bbox = 0;   ///< max / bounding-box diagonal of A
  long worst_vertex = -1;    ///< vertex of the largest displacement (-1 if none moved)
  double bbox_diagonal = 0;  ///< of A, over its finite vertices
  /// Symmetric Hausdorff distance, vertex-sampled: max over the vertices of A of the exact distance
  /// to the surface of B, and vice versa. It is a lower bound of the continuous Hausdorff distance
  /// (exact when the farthest point is a vertex, e.g. one vertex moved off a surface). Defined for
  /// any two meshes, also with different counts.
  double hausdorff = 0;
  /// Largest angle between corresponding face normals, degrees (topology equal only; faces of zero
  /// area in A or B have no normal and are skipped).
  double normal_deviation_deg = 0;
  long worst_face = -1;  ///< face of the largest normal deviation
  /// Vertices whose displacement exceeds the warn / fail threshold (a NaN vertex counts as both).
  long over_warn = 0, over_fail = 0;
};

/// Compare two meshes.
///
/// @param a     reference mesh, #Va by 3 and #Fa by 3
/// @param b     mesh to compare, #Vb by 3 and #Fb by 3
/// @param warn  displacement threshold counted in over_warn
/// @param fail  displacement threshold counted in over_fail
/// @return      the figures of MeshDiff
MeshDiff diff_meshes(const TriMesh& a, const TriMesh& b, double warn = 1e-6, double fail = 1e-6);

/// One-sided vertex-sampled distance: max over the finite vertices of `from` of the exact distance to
/// the surface of `to` (+inf if `to` has no finite face but `from` has a finite vertex).
///
/// @param from  mesh whose vertices are the samples
/// @param to    mesh whose triangles are the surface
double one_sided_distance(const TriMesh& from, const TriMesh& to);

}  // namespace deform
