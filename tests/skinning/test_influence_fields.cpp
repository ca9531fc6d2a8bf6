#include <catch2/catch.hpp>
#include <Eigen/LU>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/handles.hpp"
#include "skinning/influence_fields.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
// Handles on a grid: left column bone 0, right column bone 1, a middle vertex patch bone 2.
Eigen::VectorXi grid_handles(const TriMesh& m, int nx) {
  Eigen::VectorXi h = Eigen::VectorXi::Constant(m.V.rows(), -1);
  for (int v = 0; v < m.V.rows(); ++v) {
    const int i = v % (nx + 1);
    if (i == 0) h(v) = 0;
    if (i == nx) h(v) = 1;
  }
  return h;
}

// Oracle: the full system with the Dirichlet rows replaced by identity rows, dense partial-pivot LU.
Eigen::MatrixXd dense_dirichlet_fields(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXi& h, int bones) {
  Eigen::MatrixXd A(L);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(L.rows(), bones);
  for (int v = 0; v < L.rows(); ++v)
    if (h(v) >= 0) {
      A.row(v).setZero();
      A(v, v) = 1;
      B(v, h(v)) = 1;
    }
  return A.partialPivLu().solve(B);
}
}  // namespace

TEST_CASE("two opposite handles on a grid give the linear ramp (harmonic, zero-flux sides)") {
  // Oracle: w_1 = x solves L w = 0 exactly with w = 0 at x=0, 1 at x=1 and natural conditions on
  // the top and bottom edges (cotangent Laplacian linear precision).
  const int nx = 10;
  const TriMesh m = test::grid_mesh(nx, 7);
  const InfluenceFields f = influence_fields(m, cotangent_laplacian(m), grid_handles(m, nx), 2);
  REQUIRE((f.W.col(1) - m.V.col(0)).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE((f.W.col(0) - (1.0 - m.V.col(0).array()).matrix()).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE(f.bones_without_handle.empty());
}

TEST_CASE("influence fields match a dense LU solve, obey the maximum principle and sum to one") {
  const int nx = 9, ny = 8;
  const TriMesh m = test::grid_mesh(nx, ny);
  Eigen::VectorXi h = grid_handles(m, nx);
  h(4 * (nx + 1) + 4) = 2;  // an interior point handle
  h(4 * (nx + 1) + 5) = 2;
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  const InfluenceFields f = influence_fields(m, L, h, 4);  // bone 3 has no handle
  const Eigen::MatrixXd ref = dense_dirichlet_fields(L, h, 4);
  REQUIRE((f.W - ref).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE(f.W.minCoeff() >= -1e-14);
  REQUIRE(f.W.maxCoeff() <= 1 + 1e-14);
  REQUIRE((f.W.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
  REQUIRE(f.bones_without_handle == std::vector<int>{3});
  REQUIRE(f.W.col(3).cwiseAbs().maxCoeff() == 0.0);
  // face fields are vertex means, truncated or not they sum to 1
  const Eigen::MatrixXd H = face_averages(m.F, f.W);
  const int face = 37;
  REQUIRE(std::abs(H(face, 2) - (f.W(m.F(face, 0), 2) + f.W(m.F(face, 1), 2) + f.W(m.F(face, 2), 2)) / 3) < 1e-15);
  const SparseWeights sw = face_fields(m.F, f.W, 0.95);
  REQUIRE((sw.dense(4).rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
}

TEST_CASE("influence fields factored by either backend match a dense LU solve") {
  // The size switch picks CHOLMOD only from 1M free vertices: force each backend on a small grid
  // (with an interior handle, so the free block is not a band) against the dense oracle.
  const int nx = 14, ny = 11;
  const TriMesh m = test::grid_mesh(nx, ny);
  Eigen::VectorXi h = grid_handles(m, nx);
  h(5 * (nx + 1) + 6) = 2;
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  const Eigen::MatrixXd ref = dense_dirichlet_fields(L, h, 3);
  for (const PoissonBackend backend : {PoissonBackend::kSimplicialLdlt, PoissonBackend::kCholmodSupernodal}) {
    const InfluenceFields f = influence_fields(m, L, h, 3, "", backend);
    CHECK((f.W - ref).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((f.W.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-12);
  }
  CHECK(resolve_backend(PoissonBackend::kBySize, kCholmodFromFreeVertices - 1) == PoissonBackend::kSimplicialLdlt);
  CHECK(resolve_backend(PoissonBackend::kBySize, kCholmodFromFreeVertices) == PoissonBackend::kCholmodSupernodal);
}

TEST_CASE("truncation keeps the largest weights up to the cut-off; 1.0 disables it") {
  Eigen::MatrixXd W(3, 3);
  W << 0.97, 0.03, 0.0,   // -> 1 / 0 at 0.95
      0.5, 0.2, 0.3,      // sorted 0.5, 0.3 (sum 0.8), 0.2 (sum 1.0 >= 0.95): all kept
      0.6, 0.36, 0.04;    // 0.6, 0.36 reaches 0.96: 0.04 dropped, rescaled by 0.96
  const SparseWeights t = truncate_weights(W, 0.95);
  Eigen::MatrixXd expect(3, 3);
  expect << 1, 0, 0, 0.5, 0.2, 0.3, 0.6 / 0.96, 0.36 / 0.96, 0;
  REQUIRE((t.dense(3) - expect).cwiseAbs().maxCoeff() < 1e-15);
  REQUIRE(t.count(0) == 1);
  REQUIRE(t.bone[t.offset[1]] == 0);      // dominant first
  REQUIRE(t.bone[t.offset[1] + 1] == 2);  // then decreasing
  const SparseWeights u = truncate_weights(W, 1.0);
  REQUIRE((u.dense(3) - W).cwiseAbs().maxCoeff() == 0.0);
  REQUIRE(u.count(0) == 2);  // the exact zero is not stored
  REQUIRE_THROWS_AS(truncate_weights(W, 0.0), InternalError);  // the job parser refuses it first
}

TEST_CASE("a mesh part without a handle vertex is refused, naming the component") {
  TriMesh a = test::grid_mesh(4, 4), b = test::grid_mesh(3, 3);
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  Eigen::VectorXi h = Eigen::VectorXi::Constant(m.V.rows(), -1);
  h(0) = 0;
  h(4) = 1;
  try {
    influence_fields(m, cotangent_laplacian(m), h, 2, "handles.dmat");
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string msg = e.what();
    REQUIRE(msg.find("handles.dmat") != std::string::npos);
    REQUIRE(msg.find("component 1") != std::string::npos);
    REQUIRE(msg.find("first vertex 25") != std::string::npos);
  }
  h(30) = 1;
  REQUIRE_NOTHROW(influence_fields(m, cotangent_laplacian(m), h, 2));
}

TEST_CASE("handle files and selectors are validated with clear messages") {
  const TriMesh m = test::grid_mesh(4, 4);
  Eigen::MatrixXd vals = Eigen::MatrixXd::Constant(25, 1, -1);
  vals(3) = 1;
  REQUIRE(handles_from_values(vals, 25, 2)(3) == 1);
  CHECK_THROWS_WITH(handles_from_values(vals, 24, 2, "h.dmat"),
                    Catch::Contains("h.dmat") && Catch::Contains("25") && Catch::Contains("24 vertices"));
  vals(3) = 2;
  CHECK_THROWS_WITH(handles_from_values(vals, 25, 2), Catch::Contains("vertex 3 names bone 2"));
  vals(3) = 0.5;
  CHECK_THROWS_WITH(handles_from_values(vals, 25, 2), Catch::Contains("not a bone index"));
  Eigen::VectorXi bad = Eigen::VectorXi::Constant(25, -1);
  bad(2) = 5;
  CHECK_THROWS_WITH(influence_fields(m, cotangent_laplacian(m), bad, 2), Catch::Contains("names bone 5"));
  CHECK_THROWS_WITH(influence_fields(m, cotangent_laplacian(m), Eigen::VectorXi::Constant(20, -1), 2),
                    Catch::Contains("20 handle values") && Catch::Contains("25 vertices"));

  HandleSelector s;
  s.shape = HandleSelector::Shape::kSphere;
  s.bone = 0;
  s.centre = Eigen::Vector3d(0, 0, 0);
  s.radius = 0.3;  // catches (0,0), (0.25,0), (0,0.25)
  HandleSelector b;
  b.shape = HandleSelector::Shape::kBox;
  b.bone = 1;
  b.min = Eigen::Vector3d(0.9, -1, -1);
  b.max = Eigen::Vector3d(2, 2, 1);  // the right column
  const Eigen::VectorXi h = handles_from_selectors(m.V, {s, b}, 2);
  REQUIRE((h.array() == 0).count() == 3);
  REQUIRE((h.array() == 1).count() == 5);
  REQUIRE(h(0) == 0);
  REQUIRE(h(4) == 1);
  HandleSelector overlap = s;
  overlap.bone = 1;
  CHECK_THROWS_WITH(handles_from_selectors(m.V, {s, overlap}, 2), Catch::Contains("overlaps"));
  HandleSelector out = s;
  out.bone = 7;
  CHECK_THROWS_WITH(handles_from_selectors(m.V, {out}, 2), Catch::Contains("names bone 7"));
  HandleSelector empty = s;
  empty.centre = Eigen::Vector3d(10, 10, 10);
  CHECK_THROWS_WITH(handles_from_selectors(m.V, {empty}, 2), Catch::Contains("selects no vertex"));
}
