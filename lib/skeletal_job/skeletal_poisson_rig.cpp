#include "skeletal_job/skeletal_poisson_rig.hpp"

#include <algorithm>
#include <memory>

#include "core/error.hpp"
#include "core/log.hpp"
#include "skinning/poisson_pins.hpp"

namespace deform {
namespace {

Eigen::MatrixXi int_column(const ArrayView<int>& a) { return Eigen::Map<const Eigen::MatrixXi>(a.data, a.size, 1); }
Eigen::MatrixXd double_column(const ArrayView<double>& a) { return Eigen::Map<const Eigen::MatrixXd>(a.data, a.size, 1); }

void put_block(Blob& b, const std::string& name, const SparseRowView& M) {
  Eigen::MatrixXi shape(1, 2);
  shape << static_cast<int>(M.rows), static_cast<int>(M.cols);
  b.put(name + "_shape", shape);
  b.put(name + "_outer", int_column(M.outer));
  b.put(name + "_inner", int_column(M.inner));
  b.put(name + "_value", double_column(M.value));
}

Blob factor_blob(const PoissonFactorView& f) {
  Blob b;
  put_block(b, "Lff", f.Lff);
  put_block(b, "Lfp", f.Lfp);
  b.put("perm", int_column(f.perm));
  b.put("lcol", int_column(f.lcol));
  b.put("lrow", int_column(f.lrow));
  b.put("lval", double_column(f.lval));
  b.put("dinv", double_column(f.dinv));
  return b;
}

/// Thrown for an entry whose layout does not fit (reported by the cache, which recomputes).
void require(const std::string& misfit) {
  if (!misfit.empty()) throw RuntimeFailure(misfit);
}

template <typename Stored>
ArrayView<typename Stored::Scalar> column_view(const Blob& b, const std::string& name, int64_t rows = -1) {
  require(b.mismatch<Stored>(name, rows, 1));
  const auto m = b.view<Stored>(name);
  return {m.data(), static_cast<long>(m.rows())};
}

/// A view into the mapped entry (no copy). Index ranges and values are the stitcher's checks; here
/// only the layout (types, consistent lengths).
SparseRowView view_block(const Blob& b, const std::string& name) {
  require(b.mismatch<Eigen::MatrixXi>(name + "_shape", 1, 2));
  const auto shape = b.view<Eigen::MatrixXi>(name + "_shape");
  SparseRowView M;
  M.rows = shape(0, 0);
  M.cols = shape(0, 1);
  if (M.rows < 0 || M.cols < 0) throw RuntimeFailure("entry '" + name + "_shape' is negative");
  M.outer = column_view<Eigen::MatrixXi>(b, name + "_outer", M.rows + 1);
  M.inner = column_view<Eigen::MatrixXi>(b, name + "_inner");
  M.value = column_view<Eigen::MatrixXd>(b, name + "_value", M.inner.size);
  return M;
}

/// The factor as views into the entry, which the views keep alive (a Blob copy shares its mapping).
PoissonFactorView view_factor(const Blob& b) {
  PoissonFactorView f;
  f.Lff = view_block(b, "Lff");
  f.Lfp = view_block(b, "Lfp");
  f.perm = column_view<Eigen::MatrixXi>(b, "perm");
  f.lcol = column_view<Eigen::MatrixXi>(b, "lcol");
  f.lrow = column_view<Eigen::MatrixXi>(b, "lrow");
  f.lval = column_view<Eigen::MatrixXd>(b, "lval");
  f.dinv = column_view<Eigen::MatrixXd>(b, "dinv");
  f.owner = std::make_shared<const Blob>(b);
  return f;
}

}  // namespace

std::shared_ptr<const SkeletalDeformer> skeletal_poisson_rig(const SkeletalPrecompute& pre, StageCache& cache) {
  // The factor depends on the rest mesh, the pinned vertices and the pin mode only (eq. 2.3's
  // constrained Laplacian): not on the fields, the cut-off or the poses.
  const StitchPins stitch = rig_stitch_pins(pre.in.rest.F, pre.in.handles, pre.root_bone, pre.options);
  const std::vector<int>& pins = stitch.vertices;
  ContentHash key;
  key.add(pre.in.rest.V.data(), sizeof(double) * pre.in.rest.V.size());
  key.add(pre.in.rest.F.data(), sizeof(int) * pre.in.rest.F.size());
  key.add(pins.data(), sizeof(int) * pins.size());
  key.add(static_cast<int64_t>(pre.options.pin == PinMode::kRootHandle ? 0 : 1));
  if (pre.options.all_handles) {
    // All-handle pins (thesis 2.7): the pin rule and each pin's bone, beside the pinned vertices above.
    key.add(std::string_view("all-handle-pins"));
    key.add(stitch.bones.data(), sizeof(int) * stitch.bones.size());
  } else if (pre.options.part_pins) {
    // Part pins (rig jobs): the pin rule and each pin's bone, beside the pinned vertices above.
    key.add(std::string_view("part-pins"));
    key.add(stitch.bones.data(), sizeof(int) * stitch.bones.size());
  }
  std::shared_ptr<const SkeletalDeformer> rig;
  const std::string inputs =
      "rest mesh of " + std::to_string(pre.in.rest.V.rows()) + " vertices, " + std::to_string(pins.size()) +
      (pre.options.all_handles
           ? " pin vertices (every handle vertex by its bone), pin all-handles"
           : (pre.options.part_pins ? " pin vertices (root handle and parts' own bones), pin " : " root-handle vertices, pin ") +
                 std::string(pre.options.pin == PinMode::kRootHandle ? "root-handle" : "translation"));
  cache.get_or_compute(
      kSkeletalPoissonStage, key, inputs,
      [&] {
        // Progress lines while factoring (minutes at 2M vertices; docs/PERFORMANCE.md).
        const Heartbeat alive("skeletal Poisson factorization, " + std::to_string(pre.in.rest.V.rows()) + " vertices");
        rig = std::make_shared<const SkeletalDeformer>(pre.in.rest, pre.in.skeleton, pre.in.handles, pre.fields,
                                                       pre.options, pre.source);
        return factor_blob(rig->stitcher().factor());
      },
      // The check restores the rig: every loaded matrix is checked for its type, shape against the
      // mesh and pins, index ranges and finiteness before use; a misfit recomputes. Bad input
      // (InputError) propagates as from a fresh factorization.
      [&](const Blob& b) -> std::string {
        try {
          rig = std::make_shared<const SkeletalDeformer>(pre.in.rest, pre.in.skeleton, pre.in.handles, pre.fields,
                                                         view_factor(b), pre.options, pre.source);
          return "";
        } catch (const RuntimeFailure& e) {
          rig.reset();
          return e.what();
        }
      });
  return rig;
}

}  // namespace deform
