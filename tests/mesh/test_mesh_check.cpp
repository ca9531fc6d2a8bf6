// The counts of check_mesh against OpenMesh's half-edge structure, an independent implementation.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // OpenMesh headers under GCC 12
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "mesh/mesh_check.hpp"
#include "mesh/mesh_io.hpp"
#include "support/test_data.hpp"

using namespace deform;

typedef OpenMesh::TriMesh_ArrayKernelT<> OmTri;

/// Boundary loops counted by walking OpenMesh's boundary half-edges (next_halfedge around each hole).
static long openmesh_boundary_loops(const OmTri& m) {
  std::vector<char> seen(m.n_halfedges(), 0);
  long loops = 0;
  for (auto h : m.halfedges()) {
    if (!m.is_boundary(h) || seen[h.idx()]) continue;
    ++loops;
    auto g = h;
    do {
      seen[g.idx()] = 1;
      g = m.next_halfedge_handle(g);
    } while (g != h);
  }
  return loops;
}

/// Connected components by flood fill over OpenMesh's vertex-vertex adjacency.
static long openmesh_components(const OmTri& m) {
  std::vector<int> comp(m.n_vertices(), -1);
  long n = 0;
  for (auto v0 : m.vertices()) {
    if (comp[v0.idx()] >= 0 || m.is_isolated(v0)) continue;
    std::vector<OmTri::VertexHandle> stack{v0};
    comp[v0.idx()] = static_cast<int>(n);
    while (!stack.empty()) {
      auto v = stack.back();
      stack.pop_back();
      for (auto w : m.vv_range(v))
        if (comp[w.idx()] < 0) {
          comp[w.idx()] = static_cast<int>(n);
          stack.push_back(w);
        }
    }
    ++n;
  }
  return n;
}

TEST_CASE("boundary loops, boundary edges and components agree with OpenMesh's half-edges") {
  for (const char* name : {"elephant-with-holes.off", "holes.off", "blobby_3cc.off", "b9_mesh.off",
                           "boeing.off", "mech-holes-shark.off"}) {
    const std::string f = deform_test::cgal_mesh(name);
    INFO(name);
    OmTri om;
    omerr().disable();
    REQUIRE(OpenMesh::IO::read_mesh(om, f));
    omerr().enable();
    MeshReport rep;
    MeshReadOptions opt;
    opt.report = &rep;
    const TriMesh m = read_mesh(f, opt);
    REQUIRE(static_cast<long>(om.n_faces()) == m.F.rows());  // nothing dropped: comparable
    long boundary_edges = 0;
    for (auto e : om.edges()) boundary_edges += om.is_boundary(e);
    CHECK(rep.boundary_edges == boundary_edges);
    CHECK(rep.boundary_loops == openmesh_boundary_loops(om));
    CHECK(rep.components == openmesh_components(om));
  }
}

TEST_CASE("check_mesh on hand-made problems lists each with its index") {
  TriMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, NAN, 0, 0;
  m.F.resize(3, 3);
  m.F << 0, 1, 2, 0, 2, 2, 0, 1, 7;
  const MeshReport r = check_mesh(m);
  CHECK(!r.ok());
  REQUIRE(r.problems.size() >= 2);
  CHECK_THAT(r.problems[0], Catch::Contains("face 2 refers to vertex 7; the mesh has 5 vertices"));
  CHECK_THAT(r.problems[1], Catch::Contains("vertex 4 has a non-finite coordinate"));
  CHECK_THROWS_WITH(throw_if_invalid(r, "m.obj"),
                    Catch::StartsWith("m.obj: face 2 refers to vertex 7") && Catch::Contains("more problem"));
}
