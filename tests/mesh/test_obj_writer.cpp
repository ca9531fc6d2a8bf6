#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/error.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/obj_writer.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

using namespace deform;
using deform_test::ScratchDir;

static std::string read_file_bytes_for_test(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

static bool bit_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

/// The human with every coordinate perturbed to a full-precision double (a deformed frame).
static TriMesh perturbed_human() {
  TriMesh m = read_mesh(deform_test::data_file("skinning/context-aware/rest.obj"));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) = m.V(i, k) * (1.0 + 1.0 / 3.0) + std::sqrt(2.0) * 1e-3 * k;
  return m;
}

TEST_CASE("format_obj writes the exact text of a small mesh") {
  // expected text written by hand from the OBJ grammar
  Eigen::MatrixXd V(3, 3);
  V << 0, 0.5, -0.0, 1, 2.25, 3, 1e-20, 0.1, 7;
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 2;
  CHECK(format_obj(V, F) == "v 0 0.5 0\nv 1 2.25 3\nv 1e-20 0.1 7\nf 1 2 3\n");
  Eigen::MatrixXd UV(3, 2);
  UV << 0, 0, 1, 0, 0.5, 1;
  CHECK(format_obj(V, F, &UV) ==
        "v 0 0.5 0\nv 1 2.25 3\nv 1e-20 0.1 7\nvt 0 0\nvt 1 0\nvt 0.5 1\nf 1/1 2/2 3/3\n");
}

TEST_CASE("OBJ write then read is bit-exact and keeps the vertex order") {
  ScratchDir t("obj_roundtrip");
  const TriMesh m = perturbed_human();
  write_obj(t.file("h.obj"), m.V, m.F);
  const TriMesh r = read_mesh(t.file("h.obj"));
  CHECK(bit_equal(r.V, m.V));
  CHECK(r.F == m.F);
  // with UV: the vt lines and a/a indices must not disturb the positions
  Eigen::MatrixXd UV = m.V.leftCols(2);
  write_obj(t.file("uv.obj"), m.V, m.F, &UV);
  const TriMesh u = read_mesh(t.file("uv.obj"));
  CHECK(bit_equal(u.V, m.V));
  CHECK(u.F == m.F);
}

TEST_CASE("binary PLY write then read is bit-exact") {
  ScratchDir t("ply_roundtrip");
  const TriMesh m = perturbed_human();
  write_ply(t.file("h.ply"), m.V, m.F);
  const TriMesh r = read_mesh(t.file("h.ply"));
  CHECK(bit_equal(r.V, m.V));
  CHECK(r.F == m.F);
}

TEST_CASE("writers refuse NaN, bad shapes and bad indices, and leave no file") {
  ScratchDir t("obj_errors");
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(3, 3);
  Eigen::MatrixXi F(1, 3);
  F << 0, 1, 3;
  CHECK_THROWS_AS(write_obj(t.file("a.obj"), V, F), RuntimeFailure);
  F << 0, 1, 2;
  V(1, 1) = NAN;
  CHECK_THROWS_WITH(write_obj(t.file("a.obj"), V, F), Catch::Contains("vertex 1 is not finite"));
  CHECK_THROWS_AS(write_ply(t.file("a.ply"), V, F), RuntimeFailure);
  Eigen::MatrixXd UV(2, 2);
  V(1, 1) = 0;
  CHECK_THROWS_WITH(format_obj(V, F, &UV), Catch::Contains("UV must be #V by 2"));
  CHECK(!std::filesystem::exists(t.file("a.obj")));
}

TEST_CASE("format_obj writes every vertex line of the human (its time printed for the benchmark)") {
  const TriMesh m = perturbed_human();
  const auto t0 = std::chrono::steady_clock::now();
  const std::string s = format_obj(m.V, m.F);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  WARN("format_obj human: " << s.size() / 1e6 << " MB in " << ms << " ms");
  CHECK(s.size() > 18453 * 20);  // every vertex line is there; no timing assertion on a shared machine
}

TEST_CASE("PLY files: ASCII and truncated binary, and OpenMesh agrees on write_ply's output") {
  ScratchDir t("ply_more");
  // ASCII PLY with an extra per-vertex property and an extra element, written by hand
  const auto a = t.write("a.ply",
                         "ply\nformat ascii 1.0\ncomment hand-made\nelement vertex 4\nproperty float x\n"
                         "property float y\nproperty float z\nproperty uchar red\nelement face 1\n"
                         "property list uchar int vertex_indices\nelement edge 1\nproperty int v1\n"
                         "property int v2\nend_header\n0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n4 0 1 2 3\n0 1\n");
  const TriMesh m = read_mesh(a);
  REQUIRE(m.V.rows() == 4);
  REQUIRE(m.F.rows() == 2);  // the quad as a fan
  CHECK(m.V(2, 0) == 1);
  CHECK(m.V(2, 1) == 1);
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 3));
  // OpenMesh reads write_ply's binary file with the same topology (coordinates to float rounding)
  write_ply(t.file("b.ply"), m.V, m.F);
  MeshReadOptions om;
  om.use_openmesh = true;
  const TriMesh o = read_mesh(t.file("b.ply"), om);
  CHECK(o.F == m.F);
  CHECK(o.V == m.V);  // these coordinates are exact in float
  // truncated binary body
  std::string bytes = read_file_bytes_for_test(t.file("b.ply"));
  t.write("cut.ply", bytes.substr(0, bytes.size() - 5));
  CHECK_THROWS_WITH(read_mesh(t.file("cut.ply")), Catch::Contains("cut.ply") && Catch::Contains("truncated"));
}
