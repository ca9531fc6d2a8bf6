#include "planar_job/planar_conformal_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/log.hpp"

namespace deform {

RefineOptions read_refine_options(PlanarMethodFields& f) {
  RefineOptions opt;
  if (auto r = f.top.find("refine")) {
    if (r->is_string()) {
      if (r->as_string() != "automatic")
        r->fail("expected \"automatic\" or an object {\"mode\": \"uniform\" | \"graded\" | \"automatic\", ...}");
    } else {
      JsonObject ro(*r);
      const std::string mode = ro.get_choice("mode", {"automatic", "uniform", "graded"}, "automatic");
      opt.mode = mode == "uniform" ? RefineOptions::Mode::uniform
                 : mode == "graded" ? RefineOptions::Mode::graded
                                    : RefineOptions::Mode::automatic;
      opt.pieces = ro.get_int("pieces", 0);
      if (opt.pieces < 0 || opt.pieces > 20000) ro.get("pieces").fail("expected 0 (4 per cage vertex) .. 20000 pieces");
      opt.levels = ro.get_int("levels", opt.levels);
      if (opt.levels < 0 || opt.levels > 40) ro.get("levels").fail("expected 0..40 graded levels per corner");
      opt.ratio = ro.get_number("ratio", opt.ratio);
      if (!(opt.ratio > 0 && opt.ratio < 1)) ro.get("ratio").fail("expected a grading ratio in (0, 1)");
      opt.max_functions = ro.get_int("max_functions", opt.max_functions);
      if (opt.max_functions < 8 || opt.max_functions > 20000) ro.get("max_functions").fail("expected 8..20000");
      ro.finish();
    }
  }
  opt.samples = f.top.get_int("samples", opt.samples);
  if (opt.samples < 1 || opt.samples > 64) f.top.get("samples").fail("expected 1..64 boundary samples per piece");
  opt.tolerance = f.top.get_number("tolerance", opt.tolerance);
  if (!(opt.tolerance > 0 && opt.tolerance < 1)) f.top.get("tolerance").fail("expected a relative residual in (0, 1)");
  return opt;
}

void hash_refine_options(const RefineOptions& opt, ContentHash& key) {
  key.add(static_cast<int64_t>(opt.mode));
  key.add(static_cast<int64_t>(opt.pieces));
  key.add(static_cast<int64_t>(opt.levels));
  key.add(opt.ratio);
  key.add(static_cast<int64_t>(opt.samples));
  key.add(opt.tolerance);
  key.add(static_cast<int64_t>(opt.max_functions));
  key.add(static_cast<int64_t>(opt.corners.size()));
  for (int v : opt.corners) key.add(static_cast<int64_t>(v));
  key.add(static_cast<int64_t>(opt.vanishing.size()));
  for (double g : opt.vanishing) key.add(g);
}

double max_functions(const RefineOptions& opt, int n, int p) {
  if (opt.mode == RefineOptions::Mode::automatic) return double(opt.max_functions);
  const double pieces = std::max(opt.pieces > 0 ? opt.pieces : 4 * n, n);
  // a graded corner adds `levels` vertices on each side
  const double corners = opt.mode == RefineOptions::Mode::graded ? 2.0 * opt.levels * n : 0.0;
  return 2 * (pieces + corners) + p;
}

RefinementSize checked_refinement(const std::string& file, const Cage& cage, const Eigen::VectorXi& singular,
                                  const RefineOptions& opt) {
  const RefinementSize size = largest_refinement(cage, singular, opt);
  if (!size.within_max)
    throw JobError(file, "/refine/max_functions",
                   "the automatic refinement's smallest candidate (one uniform piece per edge of the " +
                       std::to_string(cage.z.size()) + "-vertex cage, " + std::to_string(singular.size()) +
                       " singular vertices) has s = " + std::to_string(size.smallest) +
                       " functions, above max_functions " + std::to_string(opt.max_functions) +
                       ": raise /refine/max_functions to at least " + std::to_string(size.smallest) +
                       " (memory and time grow with s squared), or use a cage of fewer vertices");
  return size;
}

nlohmann::json refinement_json(const RefinementReport& r) {
  return {{"mode", r.mode}, {"pieces", r.pieces}, {"levels", r.levels}, {"r", r.r}, {"p", r.p},
          {"s", r.s}, {"k", r.k}, {"residual", r.residual}, {"tolerance", r.tolerance}, {"met", r.met},
          {"tried", r.tried}};
}

void warn_unmet_tolerance(const std::string& file, const nlohmann::json& summary) {
  for (const char* name : {"refinement", "derivative_refinement"}) {
    const auto r = summary.find(name);
    if (r == summary.end() || !r->is_object() || !r->contains("met") || (*r)["met"].get<bool>()) continue;
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  ": /tolerance: the automatic refinement (%s) reaches a boundary residual of %.3g, above the "
                  "tolerance %.3g (best: %s %d pieces, %d levels, s = %d; see the report's tried); raise "
                  "/tolerance or fix /refine ({\"mode\": \"uniform\" | \"graded\", \"pieces\": N})",
                  name, (*r)["residual"].get<double>(), (*r)["tolerance"].get<double>(),
                  (*r)["mode"].get<std::string>().c_str(), (*r)["pieces"].get<int>(), (*r)["levels"].get<int>(),
                  (*r)["s"].get<int>());
    log_warning(file + msg);
  }
}

void put_report(Blob& blob, const std::string& name, const RefinementReport& r) {
  blob.put(name, refinement_json(r).dump());
}

nlohmann::json get_report(const Blob& blob, const std::string& name) {
  return nlohmann::json::parse(blob.get_text(name));
}

std::string report_mismatch(const Blob& blob, const std::string& name) {
  try {
    const nlohmann::json r = get_report(blob, name);
    for (const char* f : {"mode", "pieces", "levels", "r", "p", "s", "k", "residual", "tolerance", "met", "tried"})
      if (!r.contains(f)) return "entry '" + name + "' lacks '" + f + "'";
    // the types get_conformal_precompute reads them as
    (void)r["mode"].get<std::string>();
    for (const char* f : {"pieces", "levels", "r", "p", "s", "k"}) (void)r[f].get<int>();
    (void)r["residual"].get<double>();
    (void)r["met"].get<bool>();
  } catch (const std::exception& e) {
    return "entry '" + name + "' is no refinement report (" + e.what() + ")";
  }
  return "";
}

void put_refined_cage(Blob& blob, const std::string& prefix, const RefinedCage& rc) {
  blob.put(prefix + "z", Eigen::MatrixXcd(rc.z));
  Eigen::MatrixXi layout(rc.z.size(), 5);
  layout.col(0) = rc.original;
  layout.col(1) = rc.edge;
  layout.col(2) = rc.cv_minus;
  layout.col(3) = rc.cv_plus;
  layout.col(4) = rc.ce;
  blob.put(prefix + "layout", layout);
  Eigen::MatrixXi sing(rc.singular.size(), 2);
  sing.col(0) = rc.singular;
  sing.col(1) = rc.vertex_of;
  blob.put(prefix + "singular", sing);
  Eigen::MatrixXd scalars(1, 2);
  scalars << double(rc.functions), rc.scale;
  blob.put(prefix + "scalars", scalars);
}

RefinedCage get_refined_cage(const Blob& blob, const std::string& prefix) {
  RefinedCage rc;
  rc.z = blob.get_cd(prefix + "z").col(0);
  const Eigen::MatrixXi layout = blob.get_i(prefix + "layout");
  rc.original = layout.col(0);
  rc.edge = layout.col(1);
  rc.cv_minus = layout.col(2);
  rc.cv_plus = layout.col(3);
  rc.ce = layout.col(4);
  const Eigen::MatrixXi sing = blob.get_i(prefix + "singular");
  rc.singular = sing.col(0);
  rc.vertex_of = sing.col(1);
  const Eigen::MatrixXd scalars = blob.get_d(prefix + "scalars");
  rc.functions = static_cast<int>(scalars(0, 0));
  rc.scale = scalars(0, 1);
  return rc;
}

std::string refined_cage_mismatch(const Blob& b, const std::string& p, int n) {
  std::string why;
  if (!(why = b.mismatch<Eigen::MatrixXcd>(p + "z", -1, 1)).empty()) return why;
  const int64_t r = b.rows(p + "z");
  if (r < 1) return "entry '" + p + "z' has no vertices";
  if (!(why = b.mismatch<Eigen::MatrixXi>(p + "layout", r, 5)).empty()) return why;
  if (!(why = b.mismatch<Eigen::MatrixXi>(p + "singular", -1, 2)).empty()) return why;
  if (!(why = b.mismatch<Eigen::MatrixXd>(p + "scalars", 1, 2)).empty()) return why;
  const int64_t ps = b.rows(p + "singular");
  const Eigen::MatrixXd scalars = b.get_d(p + "scalars");
  if (scalars(0, 0) != double(2 * r + ps) || !(scalars(0, 1) > 0)) return "entry '" + p + "scalars' does not fit the refined cage";
  const int64_t s = 2 * r + ps;
  const auto in = [](const Eigen::VectorXi& v, int64_t lo, int64_t hi) {
    return v.size() == 0 || (v.minCoeff() >= lo && v.maxCoeff() < hi);
  };
  const Eigen::MatrixXi layout = b.get_i(p + "layout"), sing = b.get_i(p + "singular");
  if (!in(layout.col(0), -1, n) || !in(layout.col(1), 0, n) || !in(layout.col(2), 0, s) || !in(layout.col(3), 0, s) ||
      !in(layout.col(4), 0, s))
    return "entry '" + p + "layout' has an index out of range";
  if (!in(sing.col(0), 0, n) || !in(sing.col(1), 0, r)) return "entry '" + p + "singular' has an index out of range";
  return "";
}

}  // namespace deform
