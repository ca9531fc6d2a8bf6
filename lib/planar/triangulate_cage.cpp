// The one file of the project that uses CGAL (libcgal-dev, header-only). CGAL_NO_GMP keeps it
// header-only: the filtered predicates' rare exact fallback then uses Boost.Multiprecision instead
// of GMP/MPFR, so nothing needs linking. Linking CGAL::CGAL (gmp, mpfr) and dropping the define
// would only speed up near-degenerate predicate calls.
#define CGAL_NO_GMP 1
#include "planar/triangulate_cage.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <map>
#include <vector>

#include "core/error.hpp"

namespace deform {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  int index = -1;  // position in PlanarMesh::z once numbered
};
using Vb0 = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K, Vb0>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Point = K::Point_2;

}  // namespace

PlanarMesh triangulate_cage(const Cage& cage, double max_edge_length) {
  if (!(max_edge_length > 0)) throw InternalError("triangulate_cage", "max_edge_length must be positive");
  const long n = cage.z.size();
  double perimeter = 0;
  for (long j = 0; j < n; ++j) perimeter += std::abs(cage.z[(j + 1) % n] - cage.z[j]);
  if (perimeter / max_edge_length > 2e7)
    throw InternalError("triangulate_cage", "max_edge_length is too small for the cage (over 20 million boundary points)");

  CDT cdt;
  std::vector<CDT::Vertex_handle> corner(n);
  for (long j = 0; j < n; ++j) {
    corner[j] = cdt.insert(Point(cage.z[j].real(), cage.z[j].imag()));
    corner[j]->info().index = static_cast<int>(j);
  }
  // Uniform subdivision of every edge, inserted as constraint pieces, so the boundary density is set
  // by the parameter rather than by the mesher's encroachment splits alone.
  for (long j = 0; j < n; ++j) {
    const std::complex<double> a = cage.z[j], b = cage.z[(j + 1) % n];
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(b - a) / max_edge_length - 1e-9)));
    CDT::Vertex_handle prev = corner[j];
    for (int k = 1; k <= pieces; ++k) {
      CDT::Vertex_handle next;
      if (k == pieces) {
        next = corner[(j + 1) % n];
      } else {
        const std::complex<double> p = a + (b - a) * (static_cast<double>(k) / pieces);
        next = cdt.insert(Point(p.real(), p.imag()));
      }
      cdt.insert_constraint(prev, next);
      prev = next;
    }
  }
  // No seeds: the only bounded region of a simple polygon is its interior, which gets meshed.
  CGAL::refine_Delaunay_mesh_2(cdt, Criteria(0.125, max_edge_length));

  PlanarMesh mesh;
  std::vector<std::complex<double>> z(cage.z.data(), cage.z.data() + n);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    if (v->info().index >= 0) continue;  // a cage corner, already numbered
    v->info().index = static_cast<int>(z.size());
    z.emplace_back(v->point().x(), v->point().y());
  }
  std::vector<int> tri;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    for (int k = 0; k < 3; ++k) tri.push_back(f->vertex(k)->info().index);  // CGAL faces are CCW
  }
  mesh.z = Eigen::Map<Eigen::VectorXcd>(z.data(), static_cast<long>(z.size()));
  mesh.F = Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(tri.data(), static_cast<long>(tri.size() / 3), 3);
  return mesh;
}

}  // namespace deform
