#include "skinning/influence_fields.hpp"

#include <Eigen/SparseCholesky>

#include "core/error.hpp"
#include "skinning/mesh_components.hpp"
#include "skinning/poisson_stitch_cholmod.hpp"

namespace deform {

InfluenceFields influence_fields(const TriMesh& mesh, const Eigen::SparseMatrix<double>& L,
                                 const Eigen::VectorXi& handles, int bones, const std::string& source,
                                 PoissonBackend backend) {
  const int nv = static_cast<int>(mesh.V.rows());
  if (handles.size() != nv)
    throw InputError(source, "has " + std::to_string(handles.size()) + " handle values; the mesh has " +
                                 std::to_string(nv) + " vertices");
  if (L.rows() != nv || L.cols() != nv) throw InputError(source, "the Laplacian does not match the mesh");
  std::vector<long> handle_size(bones, 0);
  for (int v = 0; v < nv; ++v) {
    if (handles(v) < -1 || handles(v) >= bones)
      throw InputError(source, "vertex " + std::to_string(v) + " names bone " + std::to_string(handles(v)) +
                                   "; the skeleton has bones 0.." + std::to_string(bones - 1) + " (-1 = free)");
    if (handles(v) >= 0) ++handle_size[handles(v)];
  }
  // A component without a handle vertex has no Dirichlet data: its block of L is singular and the
  // field there is undefined, so refuse rather than let the factorization fail obscurely.
  const Eigen::VectorXi comp = vertex_components(mesh.F, nv);
  const int ncomp = comp.size() ? comp.maxCoeff() + 1 : 0;
  std::vector<char> reached(ncomp, 0);
  std::vector<int> first(ncomp, -1), size(ncomp, 0);
  for (int v = 0; v < nv; ++v) {
    if (handles(v) >= 0) reached[comp(v)] = 1;
    if (first[comp(v)] < 0) first[comp(v)] = v;
    ++size[comp(v)];
  }
  for (int c = 0; c < ncomp; ++c)
    if (!reached[c])
      throw InputError(source, "connected component " + std::to_string(c) + " of the mesh (" +
                                   std::to_string(size[c]) + " vertices, first vertex " + std::to_string(first[c]) +
                                   ") holds no handle vertex: its influence fields are undefined");

  InfluenceFields out;
  for (int b = 0; b < bones; ++b)
    if (handle_size[b] == 0) out.bones_without_handle.push_back(b);

  // Index maps: free vertices 0..nf-1, handle vertices keep their bone.
  std::vector<int> free_index(nv, -1);
  int nf = 0;
  for (int v = 0; v < nv; ++v)
    if (handles(v) < 0) free_index[v] = nf++;
  out.W = Eigen::MatrixXd::Zero(nv, bones);
  for (int v = 0; v < nv; ++v)
    if (handles(v) >= 0) out.W(v, handles(v)) = 1.0;
  if (nf > 0) {
    // Split L into the free-free block and the free-handle coupling: L_ff w_f = -L_fh w_h.
    std::vector<Eigen::Triplet<double>> tff;
    tff.reserve(L.nonZeros());
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nf, bones);
    for (int j = 0; j < nv; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) {
        const int i = static_cast<int>(it.row());
        if (free_index[i] < 0) continue;
        if (free_index[j] >= 0)
          tff.emplace_back(free_index[i], free_index[j], it.value());
        else
          rhs(free_index[i], handles(j)) -= it.value();
      }
    Eigen::SparseMatrix<double> Lff(nf, nf);
    Lff.setFromTriplets(tff.begin(), tff.end());
    Eigen::MatrixXd wf;
    if (resolve_backend(backend, nf) == PoissonBackend::kCholmodSupernodal) {
      wf = ldlt_solve(cholmod_ldlt(Lff, "influence fields"), rhs);
    } else {
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Lff);
      if (ldlt.info() != Eigen::Success)
        throw RuntimeFailure("influence fields: the constrained Laplacian could not be factored");
      wf = ldlt.solve(rhs);
    }
    for (int v = 0; v < nv; ++v)
      if (free_index[v] >= 0) out.W.row(v) = wf.row(free_index[v]);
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

std::vector<int> handle_vertices(const Eigen::VectorXi& handles, int bone) {
  std::vector<int> v;
  for (int i = 0; i < handles.size(); ++i)
    if (handles(i) == bone) v.push_back(i);
  return v;
}

}  // namespace deform
