#include "pipeline/skeletal_poisson_rig.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/log.hpp"

namespace deform {
namespace {

Eigen::MatrixXi int_column(const int* data, long size) {
  return Eigen::Map<const Eigen::MatrixXi>(data, size, 1);
}
Eigen::MatrixXd double_column(const double* data, long size) {
  return Eigen::Map<const Eigen::MatrixXd>(data, size, 1);
}

void put_block(Blob& b, const std::string& name, const Eigen::SparseMatrix<double, Eigen::RowMajor>& M) {
  Eigen::MatrixXi shape(1, 2);
  shape << static_cast<int>(M.rows()), static_cast<int>(M.cols());
  b.put(name + "_shape", shape);
  b.put(name + "_outer", int_column(M.outerIndexPtr(), M.rows() + 1));
  b.put(name + "_inner", int_column(M.innerIndexPtr(), M.nonZeros()));
  b.put(name + "_value", double_column(M.valuePtr(), M.nonZeros()));
}

Blob factor_blob(const PoissonFactor& f) {
  Blob b;
  put_block(b, "Lff", f.Lff);
  put_block(b, "Lfp", f.Lfp);
  b.put("perm", Eigen::MatrixXi(f.perm));
  b.put("lcol", Eigen::MatrixXi(f.lcol));
  b.put("lrow", Eigen::MatrixXi(f.lrow));
  b.put("lval", Eigen::MatrixXd(f.lval));
  b.put("dinv", Eigen::MatrixXd(f.dinv));
  return b;
}

/// Thrown for an entry whose layout does not fit (reported by the cache, which recomputes).
void require(const std::string& misfit) {
  if (!misfit.empty()) throw RuntimeFailure(misfit);
}

/// One copy from the mapped entry (a view) into the matrix the stitcher keeps. Index ranges and
/// values are the stitcher's checks; here only what the copy itself needs (consistent lengths).
Eigen::SparseMatrix<double, Eigen::RowMajor> load_block(const Blob& b, const std::string& name) {
  require(b.mismatch<Eigen::MatrixXi>(name + "_shape", 1, 2));
  const auto shape = b.view<Eigen::MatrixXi>(name + "_shape");
  const long rows = shape(0, 0), cols = shape(0, 1);
  if (rows < 0 || cols < 0) throw RuntimeFailure("entry '" + name + "_shape' is negative");
  require(b.mismatch<Eigen::MatrixXi>(name + "_outer", rows + 1, 1));
  require(b.mismatch<Eigen::MatrixXi>(name + "_inner", -1, 1));
  require(b.mismatch<Eigen::MatrixXd>(name + "_value", b.rows(name + "_inner"), 1));
  const auto outer = b.view<Eigen::MatrixXi>(name + "_outer");
  const auto inner = b.view<Eigen::MatrixXi>(name + "_inner");
  const auto value = b.view<Eigen::MatrixXd>(name + "_value");
  Eigen::SparseMatrix<double, Eigen::RowMajor> M(rows, cols);
  M.resizeNonZeros(inner.rows());
  std::copy(outer.data(), outer.data() + outer.size(), M.outerIndexPtr());
  std::copy(inner.data(), inner.data() + inner.size(), M.innerIndexPtr());
  std::copy(value.data(), value.data() + value.size(), M.valuePtr());
  return M;
}

template <typename Vector, typename Stored>
Vector load_column(const Blob& b, const std::string& name) {
  require(b.mismatch<Stored>(name, -1, 1));
  return b.view<Stored>(name).col(0);
}

PoissonFactor load_factor(const Blob& b) {
  PoissonFactor f;
  f.Lff = load_block(b, "Lff");
  f.Lfp = load_block(b, "Lfp");
  f.perm = load_column<Eigen::VectorXi, Eigen::MatrixXi>(b, "perm");
  f.lcol = load_column<Eigen::VectorXi, Eigen::MatrixXi>(b, "lcol");
  f.lrow = load_column<Eigen::VectorXi, Eigen::MatrixXi>(b, "lrow");
  f.lval = load_column<Eigen::VectorXd, Eigen::MatrixXd>(b, "lval");
  f.dinv = load_column<Eigen::VectorXd, Eigen::MatrixXd>(b, "dinv");
  return f;
}

}  // namespace

std::shared_ptr<const SkeletalDeformer> skeletal_poisson_rig(const SkeletalPrecompute& pre, StageCache& cache) {
  // The factor depends on the rest mesh, the pinned vertices and the pin mode only (eq. 2.3's
  // constrained Laplacian): not on the fields, the cut-off or the poses.
  const std::vector<int> pins = handle_vertices(pre.in.handles, pre.root_bone);
  ContentHash key;
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pins.data(), sizeof(int) * pins.size());
  key.add(static_cast<int64_t>(pre.options.pin == PinMode::kRootHandle ? 0 : 1));
  std::shared_ptr<const SkeletalDeformer> rig;
  cache.get_or_compute(
      kSkeletalPoissonStage, key,
      [&] {
        // Progress lines while factoring (minutes at 2M vertices; docs/PERFORMANCE.md).
        const Heartbeat alive("skeletal Poisson factorization, " + std::to_string(pre.in.rest.V.rows()) + " vertices");
        rig = std::make_shared<const SkeletalDeformer>(pre.in.rest, pre.in.skeleton, pre.in.handles, pre.fields.W,
                                                       pre.options, pre.source);
        return factor_blob(rig->stitcher().factor());
      },
      // The check restores the rig: every loaded matrix is checked for its type, shape against the
      // mesh and pins, index ranges and finiteness before use; a misfit recomputes. Bad input
      // (InputError) propagates as from a fresh factorization.
      [&](const Blob& b) -> std::string {
        try {
          rig = std::make_shared<const SkeletalDeformer>(pre.in.rest, pre.in.skeleton, pre.in.handles, pre.fields.W,
                                                         load_factor(b), pre.options, pre.source);
          return "";
        } catch (const RuntimeFailure& e) {
          rig.reset();
          return e.what();
        }
      });
  return rig;
}

}  // namespace deform
