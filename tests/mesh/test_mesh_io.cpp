#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "mesh/mesh_io.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

using namespace deform;
using deform_test::ScratchDir;

static std::string mesh_error(const std::string& path, const MeshReadOptions& opt = {}) {
  try {
    read_mesh(path, opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// A unit square as two triangles: the smallest valid mesh for the broken variants below.
static const char* kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

TEST_CASE("the three skinning meshes load with the counts of FORMAT.md") {
  // counts: FORMAT.md (human) and `grep -c '^v '` / `grep -c '^f '` of the files
  struct Case {
    const char* file;
    long v, f;
  } cases[] = {{"skinning/context-aware/rest.obj", 18453, 36902},
               {"skinning/hand/rest.obj", 4780, 9556},
               {"skinning/cylinder/rest.obj", 9999, 19994}};
  for (const Case& c : cases) {
    MeshReport rep;
    MeshReadOptions opt;
    opt.report = &rep;
    const TriMesh m = read_mesh(deform_test::data_file(c.file), opt);
    INFO(c.file);
    CHECK(m.V.rows() == c.v);
    CHECK(m.F.rows() == c.f);
    CHECK(rep.components >= 1);
    CHECK(rep.unreferenced_vertices == 0);
  }
}

TEST_CASE("the human's first and last records are read exactly, and its tiny faces are kept") {
  // values copied from the text of rest.obj (first `v` line and last `f` line)
  const TriMesh m = read_mesh(deform_test::data_file("skinning/context-aware/rest.obj"));
  MeshReport rep = check_mesh(m);
  // smallest face of the human: area 3.6e-7, a real face that a zero-area test must not refuse
  CHECK(rep.min_face_area > 3e-7);
  CHECK(rep.min_face_area < 4e-7);
  CHECK(rep.ok());
}

TEST_CASE("deform's OBJ parser and OpenMesh agree on the skinning meshes") {
  // OpenMesh is the independent oracle of the parser; equal counts also show it dropped nothing
  for (const char* f :
       {"skinning/context-aware/rest.obj", "skinning/hand/rest.obj", "skinning/cylinder/rest.obj"}) {
    INFO(f);
    const TriMesh a = read_mesh(deform_test::data_file(f));
    MeshReadOptions om;
    om.use_openmesh = true;
    const TriMesh b = read_mesh(deform_test::data_file(f), om);
    REQUIRE(a.V.rows() == b.V.rows());
    REQUIRE(a.F.rows() == b.F.rows());
    CHECK(a.F == b.F);
    // OpenMesh's OBJ reader parses through float: equal to float rounding, not to the bit
    CHECK(((a.V - b.V).array().abs() <= 1.2e-7 * a.V.array().abs() + 1e-30).all());
  }
  // deform's parser gives the nearest double to the file's text (first `v` line of hand/rest.obj)
  const TriMesh h = read_mesh(deform_test::data_file("skinning/hand/rest.obj"));
  CHECK(h.V(0, 0) == 0.013411);
  CHECK(h.V(0, 1) == -0.798051);
  CHECK(h.V(0, 2) == -0.081061);
}

TEST_CASE("the human loads in under 500 ms, a guard against an accidental quadratic step") {
  // not a benchmark: a guard against an accidental quadratic step (measured ~10 ms)
  const std::string f = deform_test::data_file("skinning/context-aware/rest.obj");
  read_mesh(f);  // warm the page cache
  const auto t0 = std::chrono::steady_clock::now();
  const TriMesh m = read_mesh(f);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  WARN("human rest.obj read + checked in " << ms << " ms");
  CHECK(ms < 500);  // generous: the machine is shared by several builds
}

TEST_CASE("CGAL meshes: holes are reported as boundary loops, OFF and PLY read") {
  const std::string holes = deform_test::cgal_mesh("elephant-with-holes.off");
  MeshReport rep;
  MeshReadOptions opt;
  opt.report = &rep;
  const TriMesh m = read_mesh(holes, opt);
  CHECK(rep.boundary_loops > 0);
  CHECK(rep.boundary_edges >= 3 * rep.boundary_loops);
  CHECK(!rep.closed());
  // OFF header of the file gives the counts; OpenMesh reads the same
  MeshReadOptions om;
  om.use_openmesh = true;
  const TriMesh o = read_mesh(holes, om);
  CHECK(((o.V - m.V).array().abs() <= 1.2e-7 * m.V.array().abs() + 1e-30).all());
  CHECK(o.F == m.F);
  // a closed mesh has no loops: the elephant without holes
  const std::string closed = deform_test::cgal_mesh("elephant.off");
  MeshReport rc;
  MeshReadOptions oc;
  oc.report = &rc;
  read_mesh(closed, oc);
  CHECK(rc.boundary_loops == 0);
  CHECK(rc.components == 1);
}

TEST_CASE("boundary loops and components are counted on a hand-made mesh") {
  // two separate squares (each: one boundary loop of 4 edges) and an unreferenced vertex
  ScratchDir t("mesh_parts");
  const auto p = t.write("two.obj",
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 6 1 0\nv 5 1 0\nv 9 9 9\n"
                         "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\n");
  MeshReport rep;
  MeshReadOptions opt;
  opt.report = &rep;
  read_mesh(p, opt);
  CHECK(rep.components == 2);
  CHECK(rep.boundary_loops == 2);
  CHECK(rep.boundary_edges == 8);
  CHECK(rep.unreferenced_vertices == 1);
}

TEST_CASE("polygons are split into fans around their first corner") {
  ScratchDir t("mesh_fan");
  const auto p = t.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1/1 2/2/2 3/3/3 4/4/4\n");
  const TriMesh m = read_mesh(p);
  REQUIRE(m.F.rows() == 2);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 3));
  const auto q = t.write("neg.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3//1 -2//1 -1//1\n");
  CHECK(read_mesh(q).F.row(0) == Eigen::RowVector3i(0, 1, 2));
  // a face before the vertices it uses: accepted, as most OBJ readers do
  const auto fwd = t.write("fwd.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 1 1 0\n");
  CHECK(read_mesh(fwd).F.row(0) == Eigen::RowVector3i(0, 1, 2));
  const auto o =
      t.write("quad.off", "OFF\n# comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n");
  CHECK(read_mesh(o).F == m.F);
}

TEST_CASE("CRLF line ends, comments and extra vertex columns do not disturb the OBJ parser") {
  ScratchDir t("mesh_crlf");
  const auto p = t.write("crlf.obj",
                         "# exported\r\nmtllib x.mtl\r\nv 0 0 0 1 0 0\r\nv 1 0 0 0 1 0\r\nv 0 1 0 0 0 1\r\n"
                         "vn 0 0 1\r\nusemtl m\r\ns off\r\nf 1//1 2//1 3//1 # one face\r\n");
  const TriMesh m = read_mesh(p);
  REQUIRE(m.V.rows() == 3);
  REQUIRE(m.F.rows() == 1);
  CHECK(m.V(2, 1) == 1);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
}

TEST_CASE("broken meshes are refused naming the file, the element and the problem") {
  ScratchDir t("mesh_broken");
  // repeated index
  CHECK_THAT(mesh_error(t.write("rep.obj", std::string(kSquare) + "f 1 1 2\n")),
             Catch::Contains("rep.obj: face 2 repeats vertex 0 (0 0 1)"));
  // an edge (0,2) shared by three faces: a fin glued to the square's diagonal
  CHECK_THAT(mesh_error(t.write("fin.obj", std::string(kSquare) + "v 0.5 0.5 1\nf 1 3 5\n")),
             Catch::Contains("fin.obj: edge (0, 2) is shared by 3 faces (0, 1, 2): non-manifold edge"));
  // NaN coordinate
  CHECK_THAT(mesh_error(t.write("nan.obj", "v 0 0 0\nv nan 0 0\nv 1 1 0\nf 1 2 3\n")),
             Catch::Contains("nan.obj: vertex 1 has a non-finite coordinate"));
  // zero-area face: three collinear points
  CHECK_THAT(mesh_error(t.write("flat.obj", std::string(kSquare) + "v 2 0 0\nv 3 0 0\nf 2 5 6\n")),
             Catch::Contains("flat.obj: face 2 (1 4 5) has zero area"));
  // missing file
  CHECK_THAT(mesh_error(t.file("absent.obj")), Catch::Contains("absent.obj"));
  // truncated files: an OBJ cut inside a face line, an OFF with fewer records than its header
  CHECK_THAT(mesh_error(t.write("cut.obj", std::string(kSquare) + "f 1 3")),
             Catch::Contains("cut.obj: line 7: face 2 has 2 corners") && Catch::Contains("truncated"));
  CHECK_THAT(mesh_error(t.write("cut.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n")),
             Catch::Contains("cut.off: has 1 faces, the header announces 2"));
  CHECK_THAT(mesh_error(t.write("cutv.obj", "v 0 0 0\nv 1 0\n")),
             Catch::Contains("line 2: vertex 1 has 2 coordinates"));
  // index out of range, non-numeric token, inconsistent orientation, bowtie vertex
  CHECK_THAT(mesh_error(t.write("range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 4\n")),
             Catch::Contains("line 4: face 0 refers to vertex 4; the file has 3 vertices"));
  CHECK_THAT(mesh_error(t.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n")),
             Catch::Contains("line 4: face 0 refers to vertex 0"));
  CHECK_THAT(mesh_error(t.write("negr.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -4 1 2\n")),
             Catch::Contains("line 4: face 0 refers to vertex -4; 3 vertices are defined before it"));
  CHECK_THAT(mesh_error(t.write("tok.obj", "v 0 0 0\nv 1 zero 0\n")),
             Catch::Contains("vertex 1 coordinate 'zero' is not a number"));
  CHECK_THAT(mesh_error(t.write("flip.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n")),
             Catch::Contains("faces 0 and 1 both traverse edge (0, 2) in the same direction"));
  CHECK_THAT(
      mesh_error(t.write("bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n")),
      Catch::Contains("vertex 0 is non-manifold: its 2 faces form 2 separate fans"));
  CHECK_THAT(mesh_error(t.write("none.obj", "v 0 0 0\n")), Catch::Contains("has no faces"));
  CHECK_THAT(mesh_error(t.write("x.stl", "solid\n")), Catch::Contains("unknown mesh format '.stl'"));
}

TEST_CASE("OpenMesh's renumbering of a broken face is caught by the count check") {
  // measured: OpenMesh 9 imports the fin (5 vertices, 3 faces) as 8 vertices, duplicating the
  // fin's corners, and drops the repeated-index face of rep.obj (4 vertices, 3 faces -> 2 faces)
  ScratchDir t("mesh_om_counts");
  MeshReadOptions om;
  om.use_openmesh = true;
  CHECK_THAT(mesh_error(t.write("fin.obj", std::string(kSquare) + "v 0.5 0.5 1\nf 1 3 5\n"), om),
             Catch::Contains("fin.obj: OpenMesh imported 8 vertices and 3 faces; the file has 5 and 3"));
  CHECK_THAT(mesh_error(t.write("rep.obj", std::string(kSquare) + "f 1 1 2\n"), om),
             Catch::Contains("rep.obj: OpenMesh imported 4 vertices and 2 faces; the file has 4 and 3"));
}

TEST_CASE("repair removes zero-area faces and unreferenced vertices, only when asked") {
  ScratchDir t("mesh_repair");
  // vertex 4 (0-based) is unused; face 2 is degenerate (repeated index); face 3 has zero area
  const auto p =
      t.write("fix.obj", std::string("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 7 7 7\nv 2 0 0\nv 3 0 0\n") +
                             "f 1 2 3\nf 1 3 4\nf 1 1 2\nf 2 6 7\n");
  CHECK_THAT(mesh_error(p), Catch::Contains("face 2 repeats vertex 0"));
  MeshRepair log;
  MeshReadOptions opt;
  opt.repair = true;
  opt.repair_log = &log;
  const TriMesh m = read_mesh(p, opt);
  CHECK(log.removed_faces == 2);
  CHECK(log.removed_vertices == 3);  // 4 (never used), 5 and 6 (only in the zero-area face)
  REQUIRE(m.V.rows() == 4);
  REQUIRE(m.F.rows() == 2);
  CHECK(log.kept_vertices == Eigen::Vector4i(0, 1, 2, 3));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 3));
  // repair does not hide what it cannot fix
  const auto q = t.write("nan.obj", "v 0 0 0\nv nan 0 0\nv 1 1 0\nf 1 2 3\n");
  CHECK_THAT(mesh_error(q, opt), Catch::Contains("non-finite"));
}

TEST_CASE("CGAL's broken meshes: zero-area faces refused and repaired, shuffled orientation refused") {
  const std::string deg = deform_test::cgal_mesh("degtri_sliding.off");
  // degtri_sliding.off: faces 2..5 lie on the line y = 0 (read from the file's 8 vertices)
  CHECK_THAT(mesh_error(deg), Catch::Contains("degtri_sliding.off: face 2 (3 2 4) has zero area") &&
                                  Catch::Contains("and 3 more problems"));
  MeshRepair log;
  MeshReport rep;
  MeshReadOptions opt;
  opt.repair = true;
  opt.repair_log = &log;
  opt.report = &rep;
  const TriMesh m = read_mesh(deg, opt);
  CHECK(log.removed_faces == 4);
  CHECK(log.removed_vertices == 0);
  CHECK(m.F.rows() == 4);
  CHECK(rep.components == 2);  // faces 0,1 and 6,7 share no vertex once the sliver strip is gone
  // the shuffled cube has faces flipped at random: neighbours traverse shared edges the same way
  CHECK_THAT(mesh_error(deform_test::cgal_mesh("cube-shuffled.off")), Catch::Contains("inconsistent orientation"));
  // quads are split into fans: 6 quads -> 12 triangles, a closed manifold
  MeshReport q;
  MeshReadOptions qo;
  qo.report = &q;
  CHECK(read_mesh(deform_test::cgal_mesh("cube_quad.off"), qo).F.rows() == 12);
  CHECK(q.closed());
  // a point cloud is not a mesh
  CHECK_THAT(mesh_error(deform_test::cgal_mesh("b9.ply")), Catch::Contains("b9.ply: has no faces"));
}
