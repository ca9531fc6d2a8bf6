#include <catch2/catch.hpp>
#include <cmath>

#include "mesh/mesh_io.hpp"
#include "mesh/obj_writer.hpp"
#include "mesh/vertex_normals.hpp"
#include "mesh/write_mesh.hpp"
#include "support/scratch.hpp"

using namespace deform;

namespace {

/// The regular octahedron with outward (counter-clockwise) faces.
TriMesh octahedron(double scale) {
  TriMesh m;
  m.V.resize(6, 3);
  m.V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  m.V *= scale;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return m;
}

}  // namespace

TEST_CASE("vertex_normals: the octahedron's normals point along its vertices (symmetry)") {
  const TriMesh m = octahedron(2.5);
  const Eigen::MatrixXd N = vertex_normals(m.V, m.F);
  for (Eigen::Index i = 0; i < 6; ++i) CHECK((N.row(i) - m.V.row(i).normalized()).norm() < 1e-15);
}

TEST_CASE("vertex_normals: weighted by area, a flat fan is its plane's normal, an unused vertex (0, 0, 1)") {
  // Two faces of areas 1/2 and 2 sqrt 2 meeting at vertex 0, tilted differently: the normal at 0 is
  // the sum of their unit normals weighted by twice their areas, worked by hand below.
  Eigen::MatrixXd V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, -2, 0, 0, 0, 2, 2, 5, 5, 5;
  Eigen::MatrixXi F(2, 3);
  F << 0, 1, 2, 0, 4, 3;
  const Eigen::MatrixXd N = vertex_normals(V, F);
  // (b - a) x (c - a): face 0: (1,0,0) x (0,1,0) = (0,0,1); face 1: (0,2,2) x (-2,0,0) = (0,-4,4).
  const Eigen::RowVector3d expect = Eigen::RowVector3d(0, -4, 5).normalized();
  CHECK((N.row(0) - expect).norm() < 1e-15);
  CHECK((N.row(1) - Eigen::RowVector3d(0, 0, 1)).norm() == 0);
  CHECK((N.row(5) - Eigen::RowVector3d(0, 0, 1)).norm() == 0);  // no face: a unit vector, not NaN
}

TEST_CASE("format_obj with normals: vn lines and a//a faces; v and f indices unchanged; read back the same") {
  Eigen::MatrixXd V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  const Eigen::MatrixXd N = vertex_normals(V, F);
  CHECK(format_obj(V, F, nullptr, &N) ==
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n");
  Eigen::MatrixXd UV(3, 2);
  UV << 0, 0, 1, 0, 0, 1;
  CHECK(format_obj(V, F, &UV, &N) ==
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1/1/1 2/2/2 3/3/3\n");
  deform_test::ScratchDir dir("vertex-normals");
  const TriMesh m = octahedron(1.0 / 3.0);
  const std::string p = (dir.path() / "o.obj").string();
  write_mesh(p, m.V, m.F, nullptr, true);
  const TriMesh back = read_mesh(p);
  CHECK(back.V == m.V);
  CHECK(back.F == m.F);
  MeshReadOptions om;
  om.use_openmesh = true;  // a second reader of the vn / a//a records
  const TriMesh back2 = read_mesh(p, om);
  CHECK(back2.F == m.F);
  CHECK((back2.V - m.V).cwiseAbs().maxCoeff() < 1e-7);
}
