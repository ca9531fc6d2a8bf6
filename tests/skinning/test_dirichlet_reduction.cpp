#include <Eigen/SparseCholesky>
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/dirichlet_reduction.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/mesh_components.hpp"
#include "synthetic.hpp"

using namespace deform;

namespace {
// The weighted path 0 - 1 - 2 - 3 - 4 with edge weights w01..w34 (a 1D Laplacian).
Eigen::SparseMatrix<double> path_laplacian(const double (&w)[4]) {
  std::vector<Eigen::Triplet<double>> t;
  for (int e = 0; e < 4; ++e) {
    t.emplace_back(e, e, w[e]);
    t.emplace_back(e + 1, e + 1, w[e]);
    t.emplace_back(e, e + 1, -w[e]);
    t.emplace_back(e + 1, e, -w[e]);
  }
  Eigen::SparseMatrix<double> L(5, 5);
  L.setFromTriplets(t.begin(), t.end());
  return L;
}
}  // namespace

TEST_CASE("Dirichlet split: free unknowns in increasing order, fixed ones in the order given") {
  const DirichletSplit s = dirichlet_split(5, {4, 1});
  CHECK(s.free == std::vector<int>{0, 2, 3});
  CHECK(s.free_index == std::vector<int>{0, -1, 1, 2, -1});
  CHECK(s.fixed_index == std::vector<int>{-1, 1, -1, -1, 0});
  CHECK(s.fixed_count == 2);
  // A repeated index keeps the column of its last occurrence; the earlier column stays empty.
  const DirichletSplit r = dirichlet_split(5, {1, 4, 1});
  CHECK(r.fixed_index[1] == 2);
  CHECK(r.fixed_count == 3);
  CHECK(r.free == std::vector<int>{0, 2, 3});
  CHECK_THROWS_AS(dirichlet_split(5, {5}), InternalError);
  CHECK_THROWS_AS(dirichlet_split(5, {-1}), InternalError);
}

TEST_CASE("Dirichlet blocks of a hand-built path Laplacian") {
  const double w[4] = {1.0, 2.0, 3.0, 4.0};
  const Eigen::SparseMatrix<double> L = path_laplacian(w);
  // Vertices 0 and 4 fixed, in the order (4, 0): free 1, 2, 3.
  const DirichletSplit s = dirichlet_split(5, {4, 0});
  const DirichletBlocks b = dirichlet_blocks(L, s);
  Eigen::MatrixXd Lff(3, 3), Lfp(3, 2);
  // rows/cols: free 1, 2, 3; fixed columns: vertex 4, then vertex 0
  Lff << w[0] + w[1], -w[1], 0,   //
      -w[1], w[1] + w[2], -w[2],  //
      0, -w[2], w[2] + w[3];
  Lfp << 0, -w[0],  //
      0, 0,         //
      -w[3], 0;
  CHECK(Eigen::MatrixXd(b.Lff) == Lff);
  CHECK(Eigen::MatrixXd(b.Lfp) == Lfp);
  CHECK(b.Lff.isCompressed());
  CHECK(b.Lff.nonZeros() == 7);  // L's structure only
  CHECK(b.Lfp.nonZeros() == 2);
  // The reduced system is the boundary value problem: the flux w_e (x_e+1 - x_e) is the same on
  // every edge, so x at vertex k is sum_{e<k} 1/w_e over sum_e 1/w_e between x_0 = 0 and x_4 = 1.
  Eigen::Vector2d xp(1.0, 0.0);  // x_4 = 1, x_0 = 0
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(b.Lff);
  const Eigen::Vector3d xf = ldlt.solve(Eigen::VectorXd(-(b.Lfp * xp)));
  const double R = 1 / w[0] + 1 / w[1] + 1 / w[2] + 1 / w[3];
  CHECK(xf(0) == Approx(1 / w[0] / R).epsilon(1e-14));
  CHECK(xf(1) == Approx((1 / w[0] + 1 / w[1]) / R).epsilon(1e-14));
  CHECK(xf(2) == Approx((1 / w[0] + 1 / w[1] + 1 / w[2]) / R).epsilon(1e-14));
  CHECK_THROWS_AS(dirichlet_blocks(L, dirichlet_split(4, {0})), InternalError);
}

TEST_CASE("Dirichlet blocks keep L's explicit zeros and every entry bitwise") {
  const TriMesh m = test::jittered_grid(6, 5, 0.4);
  Eigen::SparseMatrix<double> L = cotangent_laplacian(m);
  L.coeffRef(0, 1) = 0.0;  // an explicit zero stays a stored entry (the factorization's input)
  const std::vector<int> fixed = {17, 3, 40};
  const DirichletSplit s = dirichlet_split(static_cast<int>(L.rows()), fixed);
  const DirichletBlocks b = dirichlet_blocks(L, s);
  long nnz = 0;
  for (int j = 0; j < L.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) {
      const int i = static_cast<int>(it.row());
      if (s.free_index[i] < 0) continue;
      ++nnz;
      if (s.free_index[j] >= 0)
        CHECK(b.Lff.coeff(s.free_index[i], s.free_index[j]) == it.value());
      else
        CHECK(b.Lfp.coeff(s.free_index[i], s.fixed_index[j]) == it.value());
    }
  CHECK(b.Lff.nonZeros() + b.Lfp.nonZeros() == nnz);
  CHECK(b.Lff.coeff(s.free_index[0], s.free_index[1]) == 0.0);
}

TEST_CASE("component table and the handle-per-component check name the first part without a handle") {
  const TriMesh a = test::grid_mesh(3, 3), c = test::grid_mesh(2, 2);
  TriMesh m;
  m.V.resize(a.V.rows() + c.V.rows(), 3);
  m.V << a.V, (c.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
  m.F.resize(a.F.rows() + c.F.rows(), 3);
  m.F << a.F, (c.F.array() + static_cast<int>(a.V.rows())).matrix();
  const int nv = static_cast<int>(m.V.rows());
  const ComponentTable parts = component_table(m.F, nv);
  REQUIRE(parts.count() == 2);
  CHECK(parts.size == std::vector<int>{static_cast<int>(a.V.rows()), static_cast<int>(c.V.rows())});
  CHECK(parts.first == std::vector<int>{0, static_cast<int>(a.V.rows())});
  CHECK((parts.id.array() == vertex_components(m.F, nv).array()).all());
  CHECK(parts.describe(1) == "connected component 1 of the mesh (" + std::to_string(c.V.rows()) +
                                 " vertices, first vertex " + std::to_string(a.V.rows()) + ")");
  Eigen::VectorXi h = Eigen::VectorXi::Constant(nv, -1);
  h(2) = 0;
  CHECK_THROWS_WITH(require_handle_in_every_component(parts, h, "h.dmat"),
                    "h.dmat: " + parts.describe(1) + " holds no handle vertex: its influence fields are undefined");
  h(nv - 1) = 1;
  CHECK_NOTHROW(require_handle_in_every_component(parts, h, "h.dmat"));
  CHECK_THROWS_AS(require_handle_in_every_component(parts, h.head(3), "h.dmat"), InternalError);
}
