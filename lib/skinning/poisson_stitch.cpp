#include "skinning/poisson_stitch.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "skinning/dirichlet_reduction.hpp"
#include "skinning/ldlt_substitute.hpp"
#include "skinning/mesh_components.hpp"
#include "skinning/poisson_pins.hpp"
#include "skinning/poisson_stitch_cholmod.hpp"

namespace deform {

PoissonStitcher::PoissonStitcher(const TriMesh& rest, const Eigen::SparseMatrix<double>& L,
                                 const std::vector<int>& pins, PinMode mode, const std::string& source,
                                 PoissonBackend backend)
    : rest_V_(rest.V), F_(rest.F), pins_(pins), mode_(mode) {
  set_up(rest, source);
  if (L.rows() != nv_ || L.cols() != nv_) throw InputError(source, "the Laplacian does not match the mesh");
  factor_laplacian(L, backend);
}

PoissonStitcher::PoissonStitcher(const TriMesh& rest, PoissonFactor factor, const std::vector<int>& pins,
                                 PinMode mode, const std::string& source)
    : PoissonStitcher(rest, view_of(std::make_shared<const PoissonFactor>(std::move(factor))), pins, mode, source) {}

PoissonStitcher::PoissonStitcher(const TriMesh& rest, PoissonFactorView factor, const std::vector<int>& pins,
                                 PinMode mode, const std::string& source)
    : rest_V_(rest.V), F_(rest.F), pins_(pins), mode_(mode), f_(std::move(factor)) {
  set_up(rest, source);
  const std::string misfit = factor_misfit();
  if (!misfit.empty()) throw RuntimeFailure("the Poisson factor does not fit the mesh and pins: " + misfit);
}

void PoissonStitcher::set_up(const TriMesh& rest, const std::string& source) {
  check_faces(rest, source);
  nv_ = static_cast<int>(rest.V.rows());
  const long nf = rest.F.rows();
  const std::vector<int>& pins = pins_;
  const PinMode mode = mode_;
  if (pins.empty()) throw InputError(source, "the Poisson stitching needs at least one pinned vertex");
  std::vector<char> is_pin(nv_, 0);
  for (int p : pins) {
    if (p < 0 || p >= nv_)
      throw InputError(source, "pinned vertex " + std::to_string(p) + " is outside 0.." + std::to_string(nv_ - 1));
    if (is_pin[p]) throw InputError(source, "vertex " + std::to_string(p) + " is pinned twice");
    is_pin[p] = 1;
  }
  // Each component has its own constant in the null space of L: without a pin it floats.
  comp_ = vertex_components(rest.F, nv_);
  const int ncomp = nv_ ? comp_.maxCoeff() + 1 : 0;
  comp_pins_.assign(ncomp, {});
  for (size_t k = 0; k < pins.size(); ++k) comp_pins_[comp_(pins[k])].push_back(static_cast<int>(k));
  for (int c = 0; c < ncomp; ++c)
    if (comp_pins_[c].empty()) {
      int v = 0;
      while (comp_(v) != c) ++v;
      throw InputError(source, "connected component " + std::to_string(c) + " of the mesh (first vertex " +
                                   std::to_string(v) + ") holds no pinned vertex: its position is undetermined");
    }
  // The whole root handle, or one pin per component (poisson_pins.hpp).
  fixed_ = poisson_fixed_vertices(comp_, pins, mode);
  DirichletSplit split = dirichlet_split(nv_, fixed_);
  free_index_ = std::move(split.free_index);
  free_vertex_ = std::move(split.free);
  nfree_ = static_cast<int>(free_vertex_.size());

  // Area-weighted corner gradients: A_f grad(phi_c) = (n x e_c) / 2 with e_c the edge opposite c
  // (counter-clockwise), n the unit normal. The sum over c of A_f grad(phi_c) (S row) is the
  // divergence contribution of eq. 2.3 and G^T A G = L is the same cotangent matrix (eq. 2.1).
  grad_.resize(3 * nf);
  std::vector<int> count(nv_ + 1, 0);
  for (long f = 0; f < nf; ++f) {
    const Eigen::Vector3d p[3] = {rest.V.row(rest.F(f, 0)), rest.V.row(rest.F(f, 1)), rest.V.row(rest.F(f, 2))};
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
    for (int c = 0; c < 3; ++c) {
      grad_[3 * f + c] = 0.5 * n.cross(p[(c + 2) % 3] - p[(c + 1) % 3]);
      ++count[rest.F(f, c) + 1];
    }
  }
  corner_offset_.assign(nv_ + 1, 0);
  for (int v = 0; v < nv_; ++v) corner_offset_[v + 1] = corner_offset_[v] + count[v + 1];
  corner_.resize(3 * nf);
  std::vector<int> fill(corner_offset_.begin(), corner_offset_.end() - 1);
  for (long f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) corner_[fill[rest.F(f, c)]++] = static_cast<int>(3 * f + c);
}

void PoissonStitcher::factor_laplacian(const Eigen::SparseMatrix<double>& L, PoissonBackend backend) {
  // Reduced blocks, kept row-major for the solves.
  const DirichletBlocks blocks = dirichlet_blocks(L, dirichlet_split(nv_, fixed_));
  auto owned = std::make_shared<PoissonFactor>();
  PoissonFactor& f = *owned;
  f.Lff = blocks.Lff;
  f.Lfp = blocks.Lfp;

  f.lcol = Eigen::VectorXi::Zero(nfree_ + 1);  // the empty factor when every vertex is fixed
  backend = resolve_backend(backend, nfree_);
  factored_by_ = backend;
  if (nfree_ > 0 && backend == PoissonBackend::kCholmodSupernodal) {
    LdltArrays ldlt = cholmod_ldlt(Eigen::SparseMatrix<double>(f.Lff));  // column-major copy
    f.perm = std::move(ldlt.perm);
    f.lcol = std::move(ldlt.lcol);
    f.lrow = std::move(ldlt.lrow);
    f.lval = std::move(ldlt.lval);
    f.dinv = std::move(ldlt.dinv);
  } else if (nfree_ > 0) {
    Eigen::SparseMatrix<double> A = f.Lff;  // column-major copy for the factorization
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success)
      throw RuntimeFailure("Poisson stitching: the constrained Laplacian could not be factored");
    const auto& Lm = ldlt.matrixL().nestedExpression();
    std::vector<int> lcol(nfree_ + 1, 0), lrow;
    std::vector<double> lval;
    lrow.reserve(Lm.nonZeros());
    lval.reserve(Lm.nonZeros());
    for (int j = 0; j < nfree_; ++j) {
      for (std::remove_reference_t<decltype(Lm)>::InnerIterator it(Lm, j); it; ++it)
        if (it.row() > j) {
          lrow.push_back(static_cast<int>(it.row()));
          lval.push_back(it.value());
        }
      lcol[j + 1] = static_cast<int>(lrow.size());
    }
    f.lcol = Eigen::Map<const Eigen::VectorXi>(lcol.data(), static_cast<Eigen::Index>(lcol.size()));
    f.lrow = Eigen::Map<const Eigen::VectorXi>(lrow.data(), static_cast<Eigen::Index>(lrow.size()));
    f.lval = Eigen::Map<const Eigen::VectorXd>(lval.data(), static_cast<Eigen::Index>(lval.size()));
    const Eigen::VectorXd D = ldlt.vectorD();  // returns a copy: once, not per entry
    f.dinv.resize(nfree_);
    for (int j = 0; j < nfree_; ++j) f.dinv(j) = 1.0 / D(j);
    f.perm.resize(nfree_);
    if (ldlt.permutationP().size() == nfree_)
      for (int i = 0; i < nfree_; ++i) f.perm(i) = ldlt.permutationP().indices()(i);
    else
      for (int i = 0; i < nfree_; ++i) f.perm(i) = i;
  }
  f.Lff.makeCompressed();
  f.Lfp.makeCompressed();
  f_ = view_of(std::move(owned));
}

namespace {
template <typename T>
ArrayView<T> view_of_vector(const Eigen::Matrix<T, Eigen::Dynamic, 1>& v) {
  return {v.data(), static_cast<long>(v.size())};
}
SparseRowView view_of_block(const Eigen::SparseMatrix<double, Eigen::RowMajor>& M) {
  // Compressed (setFromTriplets, makeCompressed): outer has rows+1 starts, no gaps.
  return {M.rows(), M.cols(), {M.outerIndexPtr(), M.rows() + 1}, {M.innerIndexPtr(), M.nonZeros()},
          {M.valuePtr(), M.nonZeros()}};
}
Eigen::SparseMatrix<double, Eigen::RowMajor> copy_of_block(const SparseRowView& v) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> M(v.rows, v.cols);
  M.resizeNonZeros(v.inner.size);
  std::copy(v.outer.data, v.outer.data + v.outer.size, M.outerIndexPtr());
  std::copy(v.inner.data, v.inner.data + v.inner.size, M.innerIndexPtr());
  std::copy(v.value.data, v.value.data + v.value.size, M.valuePtr());
  return M;
}

/// Why a compressed-row block does not fit rows by cols, or "".
std::string block_misfit(const char* name, const SparseRowView& M, long rows, long cols) {
  const std::string n(name);
  if (M.rows != rows || M.cols != cols)
    return n + " is " + std::to_string(M.rows) + " x " + std::to_string(M.cols) + ", expected " +
           std::to_string(rows) + " x " + std::to_string(cols);
  if (M.outer.size != rows + 1 || M.value.size != M.inner.size) return n + " has inconsistent array lengths";
  const int* outer = M.outer.data;
  const int* inner = M.inner.data;
  const double* value = M.value.data;
  if (outer[0] != 0 || outer[rows] != M.inner.size) return n + " has inconsistent row starts";
  for (long r = 0; r < rows; ++r) {
    if (outer[r + 1] < outer[r]) return n + " has decreasing row starts";
    for (int p = outer[r]; p < outer[r + 1]; ++p) {
      if (inner[p] < 0 || inner[p] >= cols) return n + " has a column index out of range";
      if (!std::isfinite(value[p])) return n + " holds a non-finite value";
    }
  }
  return "";
}
}  // namespace

PoissonFactorView view_of(std::shared_ptr<const PoissonFactor> factor) {
  const PoissonFactor& f = *factor;
  PoissonFactorView v;
  v.Lff = view_of_block(f.Lff);
  v.Lfp = view_of_block(f.Lfp);
  v.perm = view_of_vector(f.perm);
  v.lcol = view_of_vector(f.lcol);
  v.lrow = view_of_vector(f.lrow);
  v.lval = view_of_vector(f.lval);
  v.dinv = view_of_vector(f.dinv);
  v.owner = std::move(factor);
  return v;
}

PoissonFactor copy_of(const PoissonFactorView& v) {
  PoissonFactor f;
  f.Lff = copy_of_block(v.Lff);
  f.Lfp = copy_of_block(v.Lfp);
  f.perm = v.perm.vector();
  f.lcol = v.lcol.vector();
  f.lrow = v.lrow.vector();
  f.lval = v.lval.vector();
  f.dinv = v.dinv.vector();
  return f;
}

std::string PoissonStitcher::factor_misfit() const {
  const long n = nfree_;
  std::string why = block_misfit("L_ff", f_.Lff, n, n);
  if (why.empty()) why = block_misfit("L_fp", f_.Lfp, n, static_cast<long>(fixed_.size()));
  if (!why.empty()) return why;
  if (f_.perm.size != n || f_.dinv.size != n || f_.lcol.size != n + 1)
    return "the factor's size does not match " + std::to_string(n) + " free vertices";
  std::vector<char> seen(n, 0);
  for (long i = 0; i < n; ++i) {
    const int p = f_.perm[i];
    if (p < 0 || p >= n || seen[p]) return "the permutation is not one";
    seen[p] = 1;
  }
  if (!f_.dinv.vector().allFinite()) return "D holds a non-finite value";
  const long nnz = f_.lrow.size;
  if (f_.lval.size != nnz || f_.lcol[0] != 0 || f_.lcol[n] != nnz) return "the factor's column starts do not match its entries";
  for (long j = 0; j < n; ++j) {
    if (f_.lcol[j + 1] < f_.lcol[j]) return "the factor has decreasing column starts";
    for (int p = f_.lcol[j]; p < f_.lcol[j + 1]; ++p)
      if (f_.lrow[p] <= j || f_.lrow[p] >= n) return "the factor has an entry outside its strictly lower triangle";
  }
  if (!f_.lval.vector().allFinite()) return "the factor holds a non-finite value";
  return "";
}

Eigen::MatrixXd PoissonStitcher::divergence(const std::vector<Eigen::Matrix3d>& S) const {
  Eigen::MatrixXd b;
  divergence(S, b);
  return b;
}

void PoissonStitcher::divergence(const std::vector<Eigen::Matrix3d>& S, Eigen::MatrixXd& b) const {
  if (static_cast<long>(S.size()) != F_.rows())
    throw InternalError("PoissonStitcher::divergence", "Poisson stitching got " + std::to_string(S.size()) +
                                                           " face gradients; the mesh has " +
                                                           std::to_string(F_.rows()) + " faces");
  b.resize(nv_, 3);
  // Gather per vertex (not scatter per face): each row is written by one thread, so the sums are
  // deterministic for any thread count.
  parallel_for(nv_, 4096, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      Eigen::Vector3d s = Eigen::Vector3d::Zero();
      for (int k = corner_offset_[i]; k < corner_offset_[i + 1]; ++k) {
        const int corner = corner_[k];
        s.noalias() += S[corner / 3] * grad_[corner];
      }
      b.row(i) = s.transpose();
    }
  });
}

Eigen::MatrixXd PoissonStitcher::rigid_pin_targets(const Eigen::Affine3d& transform) const {
  Eigen::MatrixXd T(pins_.size(), 3);
  for (size_t k = 0; k < pins_.size(); ++k)
    T.row(k) = (transform * Eigen::Vector3d(rest_V_.row(pins_[k]))).transpose();
  return T;
}

void PoissonStitcher::back_substitute(RowMatrix3& y) const {
  // y <- L^{-T} D^{-1} L^{-1} y, three columns per pass over the factor.
  ldlt_substitute<3>(nfree_, f_.lcol.data, f_.lrow.data, f_.lval.data, f_.dinv.data, y.data());
}

Eigen::MatrixXd PoissonStitcher::solve(const std::vector<Eigen::Matrix3d>& S, const Eigen::MatrixXd& pin_targets,
                                       PoissonStats* stats) const {
  return solve_divergence(divergence(S), pin_targets, stats);
}

Eigen::MatrixXd PoissonStitcher::solve_corner_terms(const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms,
                                                    const Eigen::MatrixXd& pin_targets, PoissonStats* stats) const {
  if (terms.rows() != 3 * F_.rows())
    throw InternalError("PoissonStitcher::solve_corner_terms", "Poisson stitching got " + std::to_string(terms.rows()) +
                                                                   " corner terms; the mesh has " +
                                                                   std::to_string(3 * F_.rows()) + " corners");
  Eigen::MatrixXd b(nv_, 3);
  // The same per-vertex gather as divergence(), the products already done by the caller.
  parallel_for(nv_, 4096, [&](long begin, long end) {
    for (long i = begin; i < end; ++i) {
      double s0 = 0, s1 = 0, s2 = 0;
      for (int k = corner_offset_[i]; k < corner_offset_[i + 1]; ++k) {
        const double* t = terms.data() + 3 * static_cast<long>(corner_[k]);
        s0 += t[0];
        s1 += t[1];
        s2 += t[2];
      }
      b(i, 0) = s0, b(i, 1) = s1, b(i, 2) = s2;
    }
  });
  return solve_divergence(b, pin_targets, stats);
}

Eigen::MatrixXd PoissonStitcher::solve_divergence(const Eigen::MatrixXd& b, const Eigen::MatrixXd& pin_targets,
                                                  PoissonStats* stats) const {
  if (pin_targets.rows() != static_cast<long>(pins_.size()) || pin_targets.cols() != 3)
    throw InternalError("PoissonStitcher::solve_divergence",
                        "Poisson stitching got " + std::to_string(pin_targets.rows()) + " by " +
                            std::to_string(pin_targets.cols()) + " pin targets; it has " +
                            std::to_string(pins_.size()) + " pins (by 3)");
  // Fixed values: the pins' targets (root-handle), or 0 for the one vertex per component whose
  // translation is corrected afterwards (translation mode).
  RowMatrix3 xp(fixed_.size(), 3);
  if (mode_ == PinMode::kRootHandle)
    xp = pin_targets;
  else
    xp.setZero();
  RowMatrix3 rhs(nfree_, 3);
  for (int k = 0; k < nfree_; ++k) rhs.row(k) = b.row(free_vertex_[k]);
  if (mode_ == PinMode::kRootHandle) rhs.noalias() -= f_.Lfp.matrix() * xp;

  RowMatrix3 y(nfree_, 3);
  for (int i = 0; i < nfree_; ++i) y.row(f_.perm[i]) = rhs.row(i);
  back_substitute(y);
  Eigen::MatrixXd X(nv_, 3);
  for (int i = 0; i < nfree_; ++i) X.row(free_vertex_[i]) = y.row(f_.perm[i]);
  for (size_t k = 0; k < fixed_.size(); ++k) X.row(fixed_[k]) = xp.row(k);

  if (stats) {
    RowMatrix3 xf(nfree_, 3);
    for (int i = 0; i < nfree_; ++i) xf.row(i) = X.row(free_vertex_[i]);
    const double nb = rhs.norm();
    const double r = (f_.Lff.matrix() * xf - rhs).norm();
    stats->relative_residual = nb > 0 ? r / nb : r;
  }

  if (mode_ == PinMode::kTranslation) {
    // Gradients fix the shape up to one translation per component: move each component so its pins'
    // centroid lands on their targets' centroid.
    const int ncomp = static_cast<int>(comp_pins_.size());
    std::vector<Eigen::RowVector3d> shift(ncomp, Eigen::RowVector3d::Zero());
    for (int c = 0; c < ncomp; ++c) {
      Eigen::RowVector3d have = Eigen::RowVector3d::Zero(), want = Eigen::RowVector3d::Zero();
      for (int k : comp_pins_[c]) {
        have += X.row(pins_[k]);
        want += pin_targets.row(k);
      }
      shift[c] = (want - have) / static_cast<double>(comp_pins_[c].size());
    }
    for (int v = 0; v < nv_; ++v) X.row(v) += shift[comp_(v)];
  }
  return X;
}

}  // namespace deform
