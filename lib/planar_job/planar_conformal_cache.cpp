#include "planar_job/planar_conformal_cache.hpp"

#include "planar_job/planar_conformal_options.hpp"

namespace deform {
namespace {

Eigen::MatrixXd column(const Eigen::VectorXd& v) { return Eigen::MatrixXd(v); }

}  // namespace

void put_conformal_precompute(Blob& b, const std::string& p, const ConformalPrecompute& pre) {
  put_refined_cage(b, p + "refined.", pre.refined);
  b.put(p + "samples.w", Eigen::MatrixXcd(pre.samples.w));
  b.put(p + "samples.weight", column(pre.samples.weight));
  b.put(p + "samples.piece", Eigen::MatrixXi(pre.samples.piece));
  b.put(p + "samples.t", column(pre.samples.t));
  b.put(p + "hilbert_at_samples", pre.hilbert_at_samples);
  Eigen::MatrixXi method(1, 1);
  method(0, 0) = static_cast<int>(pre.method);
  b.put(p + "method", method);
  b.put(p + "antiderivative.q", pre.antiderivative.q);
  b.put(p + "antiderivative.r", pre.antiderivative.r);
  b.put(p + "antiderivative.sqrt_weight", column(pre.antiderivative.sqrt_weight));
  b.put(p + "integration", pre.integration);
  b.put(p + "anchor_coords", pre.anchor_coords);
  b.put(p + "anchor_derivs", pre.anchor_derivs);
  b.put(p + "vertex_coords", pre.vertex_coords);
  put_report(b, p + "report", pre.report);
}

ConformalPrecompute get_conformal_precompute(const Blob& b, const std::string& p) {
  ConformalPrecompute pre;
  pre.refined = get_refined_cage(b, p + "refined.");
  pre.samples.w = b.get_cd(p + "samples.w").col(0);
  pre.samples.weight = b.get_d(p + "samples.weight").col(0);
  pre.samples.piece = b.get_i(p + "samples.piece").col(0);
  pre.samples.t = b.get_d(p + "samples.t").col(0);
  pre.hilbert_at_samples = b.get_cd(p + "hilbert_at_samples");
  pre.method = static_cast<AntiderivativeMethod>(b.get_i(p + "method")(0, 0));
  pre.antiderivative.q = b.get_cd(p + "antiderivative.q");
  pre.antiderivative.r = b.get_cd(p + "antiderivative.r");
  pre.antiderivative.sqrt_weight = b.get_d(p + "antiderivative.sqrt_weight").col(0);
  pre.integration = b.get_d(p + "integration");
  pre.anchor_coords = b.get_cd(p + "anchor_coords");
  pre.anchor_derivs = b.get_cd(p + "anchor_derivs");
  pre.vertex_coords = b.get_cd(p + "vertex_coords");
  const nlohmann::json r = get_report(b, p + "report");
  RefinementReport& rep = pre.report;
  rep.mode = r["mode"];
  rep.pieces = r["pieces"];
  rep.levels = r["levels"];
  rep.r = r["r"];
  rep.p = r["p"];
  rep.s = r["s"];
  rep.k = r["k"];
  rep.residual = r["residual"];
  rep.tolerance = r["tolerance"];
  rep.met = r["met"];
  rep.tried = r["tried"];
  return pre;
}

std::string conformal_precompute_mismatch(const Blob& b, const std::string& p, int n) {
  std::string why = refined_cage_mismatch(b, p + "refined.", n);
  if (!why.empty()) return why;
  if (!(why = report_mismatch(b, p + "report")).empty()) return why;
  const int64_t r = b.rows(p + "refined.z"), ps = b.rows(p + "refined.singular"), s = 2 * r + ps;
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "samples.w", -1, 1)).empty()) return why;
  const int64_t k = b.rows(p + "samples.w");
  if (k < 1) return "entry '" + p + "samples.w' has no samples";
  for (const char* e : {"samples.weight", "samples.t"})
    if (!(why = b.mismatch<Eigen::MatrixXd>(p + e, k, 1)).empty()) return why;
  if (!(why = b.mismatch<Eigen::MatrixXi>(p + "samples.piece", k, 1)).empty()) return why;
  const Eigen::MatrixXi piece = b.get_i(p + "samples.piece");
  if (piece.minCoeff() < 0 || piece.maxCoeff() >= r) return "entry '" + p + "samples.piece' names a piece the cage does not have";
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "hilbert_at_samples", k, 2 * ps)).empty()) return why;
  if (!(why = b.mismatch<Eigen::MatrixXi>(p + "method", 1, 1)).empty()) return why;
  const int method = b.get_i(p + "method")(0, 0);
  if (method != static_cast<int>(AntiderivativeMethod::derivative_fit) &&
      method != static_cast<int>(AntiderivativeMethod::boundary_integral))
    return "entry '" + p + "method' is no antiderivative method";
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "antiderivative.q", -1, s)).empty()) return why;
  const int64_t q_rows = b.rows(p + "antiderivative.q");
  if (q_rows != k && q_rows != k + 1) return "entry '" + p + "antiderivative.q' has " + std::to_string(q_rows) + " rows for " + std::to_string(k) + " samples";
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "antiderivative.r", s, s)).empty()) return why;
  if (!(why = b.mismatch<Eigen::MatrixXd>(p + "antiderivative.sqrt_weight", k, 1)).empty()) return why;
  if (method == static_cast<int>(AntiderivativeMethod::boundary_integral)) {
    if (k % r != 0) return "entry '" + p + "samples.w' holds no whole number of samples per piece";
    if (!(why = b.mismatch<Eigen::MatrixXd>(p + "integration", k / r, k / r)).empty()) return why;
  }
  // one row of s at the anchor point, or empty (0 x 0) without one
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "anchor_coords", -1, -1)).empty()) return why;
  const int64_t anchors = b.rows(p + "anchor_coords");
  if (anchors > 1) return "entry '" + p + "anchor_coords' has more than one row";
  if (anchors == 1 && !(why = b.mismatch<Eigen::MatrixXcd>(p + "anchor_coords", 1, s)).empty()) return why;
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "anchor_derivs", anchors, anchors == 1 ? s : -1)).empty()) return why;
  return b.mismatch<Eigen::MatrixXcd>(p + "vertex_coords", n, s);
}

}  // namespace deform
