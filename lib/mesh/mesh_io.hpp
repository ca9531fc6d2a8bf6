#pragma once
// Reading triangle meshes (OBJ, OFF, PLY) into the exchange struct, with the checks of mesh_check.
#include <string>

#include "mesh/mesh_check.hpp"
#include "mesh/tri_mesh.hpp"

namespace deform {

/// How read_mesh reads and what it may change.
struct MeshReadOptions {
  /// Remove degenerate faces (zero area or a repeated index) and then unreferenced vertices
  /// (repair_mesh) before the checks. This RENUMBERS vertices when any are removed, so per-vertex
  /// data (handles.dmat) no longer lines up: only on request, and the removals are in `repair_log`.
  bool repair = false;
  /// Read with OpenMesh instead of deform's own parsers.
  /// Slower than deform's parser plus all checks (docs/PERFORMANCE_HISTORY.md, "Mesh reading"),
  /// it parses coordinates through float (values agree only to
  /// float rounding, 1.2e-7 relative), and its count check can only say that something was dropped,
  /// not which face. Its PLY reader also rounds double coordinates to float, so write_ply's files
  /// would not read back exactly. Kept as the cross-check oracle of the tests. Not thread-safe:
  /// OpenMesh's global error stream is muted while it reads.
  bool use_openmesh = false;
  /// Run check_mesh and refuse invalid meshes. `deform diff` turns this off: an output holding a
  /// NaN vertex or a degenerate face must still be compared and reported, not refused.
  bool check = true;
  /// Relative zero-area tolerance (see kZeroAreaRel).
  double zero_area_rel = kZeroAreaRel;
  /// Out, optional: what repair removed (set when repair is true).
  MeshRepair* repair_log = nullptr;
  /// Out, optional: the report of check_mesh on the returned mesh (components, boundary loops).
  MeshReport* report = nullptr;
};

/// Read a triangle mesh, keeping the file's vertex order and count exactly.
///
/// Formats by extension (case-insensitive):
/// - `.obj`: `v x y z [extras]`; `f` with `a`, `a/b`, `a/b/c`, `a//c`, negative (relative) indices
///   and references to vertices defined later; other records ignored.
/// - `.off`: ASCII, also COFF/NOFF; per-vertex extras and face colours ignored; `#` comments.
/// - `.ply`: ASCII or binary of either byte order; vertex x y z of any scalar type, face
///   vertex_indices; other properties and elements skipped.
/// Polygons with more than 3 corners are split into a fan (0,i,i+1) around their first corner, in
/// file order: exact for convex polygons; a non-convex polygon's fan may fold or give a zero-area
/// triangle, which the checks then refuse.
///
/// Face indices in messages are those of the returned triangles (0-based): for a file of triangles
/// they are the file's face order; line numbers are given where the parser finds the problem.
///
/// All formats are parsed by deform itself by default. OpenMesh silently drops or duplicates
/// vertices of non-manifold or repeated-index faces: when it is used (use_openmesh), its vertex and
/// face counts are compared with the counts in the file and the mesh is refused if they differ.
///
/// @param path  mesh file
/// @param opt   options (repair, reader), see MeshReadOptions
/// @return      #V by 3 positions, #F by 3 0-based indices
/// @throws InputError naming the file and, for each refusal, the face/vertex/line and the problem:
///   missing or unreadable file, unknown extension, truncated file (fewer records than announced, a
///   face or vertex line cut short), non-numeric token, index out of range, non-finite coordinate,
///   repeated index in a face, zero-area face, edge shared by more than two faces, inconsistently
///   oriented neighbours, non-manifold vertex, no faces, OpenMesh count mismatch.
TriMesh read_mesh(const std::string& path, const MeshReadOptions& opt = {});

}  // namespace deform
