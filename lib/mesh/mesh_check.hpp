#pragma once
// Validity checks of a triangle mesh before any solver sees it (docs/DESIGN.md section 2): degenerate
// triangles give infinite cotangents, non-manifold configurations break the half-edge assumptions
// of the Laplacian and of OpenMesh, NaN coordinates poison every solve.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mesh/tri_mesh.hpp"

namespace deform {

/// What check_mesh found. The counts are information; `problems` are reasons to refuse the mesh.
struct MeshReport {
  long vertices = 0;        ///< #V
  long faces = 0;           ///< #F
  long components = 0;      ///< connected parts (faces sharing a vertex), isolated vertices not counted
  long boundary_edges = 0;  ///< edges with exactly one face
  long boundary_loops = 0;  ///< connected chains of boundary edges (holes and open rims)
  long unreferenced_vertices = 0;  ///< vertices used by no face (a zero row in a Laplacian)
  double bbox_diagonal = 0;        ///< length of the bounding-box diagonal of all vertices
  double min_face_area = 0;        ///< smallest triangle area (0 without faces)
  long smallest_face = -1;         ///< its face index
  long problem_count = 0;          ///< total number of problems (problems holds at most the first 20)
  /// Human-readable reasons to refuse, e.g. "face 7 repeats vertex 3 (3 3 5)", in the order
  /// checked: index range, finite coordinates, repeated indices, zero area, non-manifold edges,
  /// inconsistent orientation, non-manifold vertices, no faces.
  std::vector<std::string> problems;
  bool ok() const { return problem_count == 0; }
  bool closed() const { return boundary_edges == 0; }
};

/// Relative zero-area tolerance: a face is degenerate if area <= kZeroAreaRel * bbox_diagonal^2.
/// 1e-12 refuses collinear and coincident corners but keeps small real faces: the human's smallest
/// face has area 3.6e-7 with a bounding-box diagonal near 2 (ratio ~1e-7).
constexpr double kZeroAreaRel = 1e-12;

/// Check a mesh and count its parts.
///
/// @param mesh          #V by 3 positions, #F by 3 0-based indices
/// @param zero_area_rel relative tolerance of the zero-area test (see kZeroAreaRel)
/// @return              counts and the list of problems (empty if the mesh is usable)
MeshReport check_mesh(const TriMesh& mesh, double zero_area_rel = kZeroAreaRel);

/// Throw the first problem of `report`, if any, as an InputError naming `file`
/// (with "and N more problems" when there are several).
///
/// @param report  result of check_mesh
/// @param file    file name for the message (may be empty)
/// @throws InputError
void throw_if_invalid(const MeshReport& report, const std::string& file);

/// What repair_mesh changed.
struct MeshRepair {
  long removed_faces = 0;     ///< degenerate faces removed (zero area or repeated index)
  long removed_vertices = 0;  ///< unreferenced vertices removed
  /// #V_new: old index of each kept vertex, so per-vertex data (handles, weights) can be remapped
  Eigen::VectorXi kept_vertices;
};

/// Remove degenerate faces (a repeated index, or area <= zero_area_rel * bbox_diagonal^2) and then
/// every vertex no face uses, renumbering the rest in their original order. Non-manifold
/// configurations and NaN coordinates of used vertices are left for check_mesh to refuse: they
/// have no repair that keeps the user's intent.
///
/// @param mesh          in/out: the mesh to repair
/// @param zero_area_rel relative tolerance of the zero-area test
/// @return              what was removed and the vertex map
MeshRepair repair_mesh(TriMesh& mesh, double zero_area_rel = kZeroAreaRel);

/// Area of face f (half the norm of the edge cross product).
double face_area(const TriMesh& mesh, long f);

}  // namespace deform
