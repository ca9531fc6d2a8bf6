#include "pipeline/planar_conformal_cache.hpp"

#include "pipeline/planar_conformal_options.hpp"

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
  b.put(p + "antiderivative.qr", pre.antiderivative.qr);
  b.put(p + "antiderivative.hcoeffs", Eigen::MatrixXcd(pre.antiderivative.hcoeffs));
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
  pre.antiderivative.qr = b.get_cd(p + "antiderivative.qr");
  pre.antiderivative.hcoeffs = b.get_cd(p + "antiderivative.hcoeffs").col(0);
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

}  // namespace deform
