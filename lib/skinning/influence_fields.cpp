#include "skinning/influence_fields.hpp"

#include <Eigen/SparseCholesky>

#include "core/error.hpp"
#include "skinning/dirichlet_reduction.hpp"
#include "skinning/mesh_components.hpp"
#include "skinning/poisson_stitch_cholmod.hpp"

namespace deform {

void require_handle_in_every_component(const ComponentTable& parts, const Eigen::VectorXi& handles,
                                       const std::string& source) {
  if (handles.size() != parts.id.size())
    throw InternalError("require_handle_in_every_component", "got " + std::to_string(handles.size()) +
                                                                 " handle values for " +
                                                                 std::to_string(parts.id.size()) + " vertices");
  std::vector<char> reached(parts.count(), 0);
  for (Eigen::Index v = 0; v < handles.size(); ++v)
    if (handles(v) >= 0) reached[parts.id(v)] = 1;
  for (int c = 0; c < parts.count(); ++c)
    if (!reached[c])
      throw InputError(source, parts.describe(c) + " holds no handle vertex: its influence fields are undefined");
}

namespace {

/// Bone counts of handle vertices, after checking that every handle names a bone.
std::vector<long> checked_handle_sizes(const Eigen::VectorXi& handles, int bones, const std::string& source) {
  std::vector<long> handle_size(bones, 0);
  for (Eigen::Index v = 0; v < handles.size(); ++v) {
    if (handles(v) < -1 || handles(v) >= bones)
      throw InputError(source, "vertex " + std::to_string(v) + " names bone " + std::to_string(handles(v)) +
                                   "; the skeleton has bones 0.." + std::to_string(bones - 1) + " (-1 = free)");
    if (handles(v) >= 0) ++handle_size[handles(v)];
  }
  return handle_size;
}

/// The free vertices' fields, nf by #B: L_ff w_f = -L_fh w_h (eq. 2.1), one factorization for
/// every bone's right-hand side. `handle_vertex` is the split's fixed list (increasing).
Eigen::MatrixXd solve_free_fields(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXi& handles, int bones,
                                  const std::vector<int>& handle_vertex, const DirichletSplit& split,
                                  PoissonBackend backend) {
  const DirichletBlocks blocks = dirichlet_blocks(L, split);
  const int nf = static_cast<int>(split.free.size());
  // w_h is 1 in the handle's bone column: -L_fh w_h subtracts each handle's coupling from its
  // bone's column, in increasing handle vertex order (the columns of L_fh).
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, bones);
  for (int k = 0; k < blocks.Lfp.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(blocks.Lfp, k); it; ++it)
      rhs(it.row(), handles(handle_vertex[k])) -= it.value();
  if (resolve_backend(backend, nf) == PoissonBackend::kCholmodSupernodal)
    return ldlt_solve(cholmod_ldlt(blocks.Lff, "influence fields"), rhs);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(blocks.Lff);
  if (ldlt.info() != Eigen::Success)
    throw RuntimeFailure("influence fields: the constrained Laplacian could not be factored");
  return ldlt.solve(rhs);
}

}  // namespace

InfluenceFields influence_fields(const TriMesh& mesh, const Eigen::SparseMatrix<double>& L,
                                 const Eigen::VectorXi& handles, int bones, const std::string& source,
                                 PoissonBackend backend) {
  const int nv = static_cast<int>(mesh.V.rows());
  if (handles.size() != nv)
    throw InputError(source, "has " + std::to_string(handles.size()) + " handle values; the mesh has " +
                                 std::to_string(nv) + " vertices");
  if (L.rows() != nv || L.cols() != nv) throw InputError(source, "the Laplacian does not match the mesh");
  const std::vector<long> handle_size = checked_handle_sizes(handles, bones, source);
  // A component without a handle vertex has no Dirichlet data: its block of L is singular and the
  // field there is undefined, so refuse rather than let the factorization fail obscurely.
  require_handle_in_every_component(component_table(mesh.F, nv), handles, source);

  InfluenceFields out;
  for (int b = 0; b < bones; ++b)
    if (handle_size[b] == 0) out.bones_without_handle.push_back(b);
  // Free vertices 0..nf-1 (increasing), the handle vertices fixed to 1 in their bone's field.
  const std::vector<int> handle_vertex = all_handle_vertices(handles);
  const DirichletSplit split = dirichlet_split(nv, handle_vertex);
  out.W = Eigen::MatrixXd::Zero(nv, bones);
  for (int v : handle_vertex) out.W(v, handles(v)) = 1.0;
  if (!split.free.empty()) {
    const Eigen::MatrixXd wf = solve_free_fields(L, handles, bones, handle_vertex, split, backend);
    for (size_t k = 0; k < split.free.size(); ++k) out.W.row(split.free[k]) = wf.row(static_cast<Eigen::Index>(k));
  }
  out.min_value = out.W.minCoeff();
  out.max_value = out.W.maxCoeff();
  return out;
}

Eigen::MatrixXd face_averages(const Eigen::MatrixXi& F, const Eigen::MatrixXd& W) {
  Eigen::MatrixXd H(F.rows(), W.cols());
  // Column by column: W and H are column-major, so each pass reads one field and writes one column
  // contiguously (row by row strode through both). Same sums in the same order.
  for (long k = 0; k < W.cols(); ++k) {
    const double* w = W.col(k).data();
    double* h = H.col(k).data();
    for (long f = 0; f < F.rows(); ++f) h[f] = (w[F(f, 0)] + w[F(f, 1)] + w[F(f, 2)]) / 3.0;
  }
  return H;
}

SparseWeights face_fields(const Eigen::MatrixXi& F, const Eigen::MatrixXd& W, double cutoff) {
  // The averages of face_averages, row by row into the truncation (same sums, same order).
  return truncate_rows(F.rows(), static_cast<int>(W.cols()),
                       [&](long f, double* h) {
                         for (long k = 0; k < W.cols(); ++k) h[k] = (W(F(f, 0), k) + W(F(f, 1), k) + W(F(f, 2), k)) / 3.0;
                       },
                       cutoff);
}

int default_root_bone(const Eigen::VectorXi& bone_parent, const Eigen::VectorXi& handles) {
  for (int b = 0; b < bone_parent.size(); ++b)
    if (bone_parent(b) < 0 && (handles.array() == b).any()) return b;
  throw InputError("", "no root bone (a bone leaving a root joint) has a handle: the Poisson stitching "
                       "has nothing to pin");
}

std::vector<int> all_handle_vertices(const Eigen::VectorXi& handles) {
  std::vector<int> v;
  for (int i = 0; i < handles.size(); ++i)
    if (handles(i) >= 0) v.push_back(i);
  return v;
}

std::vector<int> handle_vertices(const Eigen::VectorXi& handles, int bone) {
  std::vector<int> v;
  for (int i = 0; i < handles.size(); ++i)
    if (handles(i) == bone) v.push_back(i);
  return v;
}

}  // namespace deform
