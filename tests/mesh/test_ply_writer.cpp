// write_coloured_ply against three readers: deform's own (positions and faces to the bit),
// OpenMesh (an independent implementation: vertex colours) and the test's property reader
// (colours and scalar fields by name).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // OpenMesh headers under GCC 12
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/error.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/ply_writer.hpp"
#include "support/coloured_ply.hpp"
#include "support/scratch.hpp"

using namespace deform;
using deform_test::ScratchDir;

namespace {

struct Fixture {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 3> rgb;
  Eigen::VectorXd s;
};

/// A 3 x 3 grid of vertices at irrational coordinates, 8 triangles, colours 0..255 in every channel.
Fixture grid() {
  Fixture f;
  f.V.resize(9, 3);
  f.rgb.resize(9, 3);
  f.s.resize(9);
  for (int i = 0; i < 9; ++i) {
    f.V.row(i) << (i % 3) / 3.0, (i / 3) * std::sqrt(2.0), 0.05 - 0.1 * i;
    f.rgb.row(i) << static_cast<unsigned char>(i * 31), static_cast<unsigned char>(255 - i * 31),
        static_cast<unsigned char>(i == 4 ? 255 : 7);
    f.s[i] = 0.5 * i - 1.25;
  }
  f.F.resize(8, 3);
  int k = 0;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      const int a = y * 3 + x;
      f.F.row(k++) << a, a + 1, a + 4;
      f.F.row(k++) << a, a + 4, a + 3;
    }
  return f;
}

std::string bytes_of(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("write_coloured_ply reads back: positions by read_mesh, colours by OpenMesh, scalars by name") {
  const ScratchDir dir("ply-writer");
  const Fixture f = grid();
  const std::string path = (dir / "c.ply").string();
  write_coloured_ply(path, f.V, f.F, f.rgb, {{"distance", f.s}}, {"a comment"});

  const TriMesh m = read_mesh(path);
  REQUIRE(m.V.rows() == 9);
  CHECK(std::memcmp(m.V.data(), f.V.data(), sizeof(double) * 27) == 0);
  CHECK(m.F == f.F);

  OpenMesh::TriMesh_ArrayKernelT<> om;
  om.request_vertex_colors();
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexColor | OpenMesh::IO::Options::Binary |
                              OpenMesh::IO::Options::LSB;
  REQUIRE(OpenMesh::IO::read_mesh(om, path, opt));
  REQUIRE(om.n_vertices() == 9);
  REQUIRE(om.n_faces() == 8);
  CHECK(opt.check(OpenMesh::IO::Options::VertexColor));
  for (int i = 0; i < 9; ++i) {
    const auto c = om.color(OpenMesh::VertexHandle(i));
    for (int k = 0; k < 3; ++k) CHECK(int(c[k]) == int(f.rgb(i, k)));
    const auto p = om.point(OpenMesh::VertexHandle(i));
    for (int k = 0; k < 3; ++k) CHECK(p[k] == Approx(f.V(i, k)).margin(1e-6));
  }

  const deform_test::PlyVertices pv = deform_test::read_ply_vertices(path);
  REQUIRE(pv.count == 9);
  REQUIRE(pv.comments == std::vector<std::string>{"a comment"});
  for (int i = 0; i < 9; ++i) {
    CHECK(pv.props.at("red")[i] == f.rgb(i, 0));
    CHECK(pv.props.at("blue")[i] == f.rgb(i, 2));
    CHECK(pv.props.at("distance")[i] == static_cast<float>(f.s[i]));
  }
}

TEST_CASE("write_coloured_ply: same bytes for the same mesh; bad arguments refused, nothing written") {
  const ScratchDir dir("ply-writer-bad");
  Fixture f = grid();
  const std::string a = (dir / "a.ply").string(), b = (dir / "b.ply").string();
  write_coloured_ply(a, f.V, f.F, f.rgb);
  f.V(0, 0) = -0.0;  // -0 (the fixture has +0 there) is written as 0
  write_coloured_ply(b, f.V, f.F, f.rgb);
  CHECK(bytes_of(a) == bytes_of(b));
  const std::string bad = (dir / "bad.ply").string();
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, f.F, f.rgb.topRows(8)), RuntimeFailure);
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, f.F, f.rgb, {{"x", f.s}}), RuntimeFailure);
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, f.F, f.rgb, {{"d d", f.s}}), RuntimeFailure);
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, f.F, f.rgb, {{"d", f.s.head(3)}}), RuntimeFailure);
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, f.F, f.rgb, {}, {"two\nlines"}), RuntimeFailure);
  Eigen::MatrixXi F = f.F;
  F(0, 0) = 9;
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, F, f.rgb), RuntimeFailure);
  f.V(3, 1) = NAN;
  CHECK_THROWS_AS(write_coloured_ply(bad, f.V, f.F, f.rgb), RuntimeFailure);
  CHECK_FALSE(std::filesystem::exists(bad));
}
