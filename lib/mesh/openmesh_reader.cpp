#include "mesh/openmesh_reader.hpp"

// OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized inside std::vector (a false
// positive in its headers, instantiated here): silenced for this file only.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "core/error.hpp"

namespace deform {

namespace {
struct OmTraits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;  // doubles, although the readers parse through float
};
typedef OpenMesh::PolyMesh_ArrayKernelT<OmTraits> OmMesh;

}  // namespace

PolygonSoup read_with_openmesh(const std::string& path, long expected_vertices, long expected_faces) {
  OmMesh om;
  OpenMesh::IO::Options o;
  // OpenMesh writes its complaints ("complex edge", missing .mtl) to stderr; our own message
  // replaces them.
  const bool err_on = omerr().is_enabled(), log_on = omlog().is_enabled();
  omerr().disable();
  omlog().disable();
  const bool ok = OpenMesh::IO::read_mesh(om, path, o);
  if (err_on) omerr().enable();
  if (log_on) omlog().enable();
  if (!ok) throw InputError(path, "OpenMesh cannot read this file (corrupt or truncated?)");
  const long nv = static_cast<long>(om.n_vertices()), nf = static_cast<long>(om.n_faces());
  if ((expected_vertices >= 0 && nv != expected_vertices) || (expected_faces >= 0 && nf != expected_faces))
    throw InputError(path, "OpenMesh imported " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                               " faces; the file has " + std::to_string(expected_vertices) + " and " +
                               std::to_string(expected_faces) +
                               ": it dropped or duplicated vertices of non-manifold or "
                               "repeated-index faces, which would renumber per-vertex data. "
                               "Fix the mesh (an OBJ or OFF copy read without OpenMesh names the "
                               "offending face)");
  PolygonSoup m;
  m.xyz.resize(3 * nv);
  for (long v = 0; v < nv; ++v) {
    const auto& p = om.point(OmMesh::VertexHandle(static_cast<int>(v)));
    for (int k = 0; k < 3; ++k) m.xyz[3 * v + k] = p[k];
  }
  m.face_sizes.reserve(nf);
  m.corners.reserve(3 * nf);
  for (long f = 0; f < nf; ++f) {
    int n = 0;
    for (auto fv : om.fv_range(OmMesh::FaceHandle(static_cast<int>(f)))) {
      m.corners.push_back(fv.idx());
      ++n;
    }
    m.face_sizes.push_back(n);
  }
  return m;
}

}  // namespace deform
