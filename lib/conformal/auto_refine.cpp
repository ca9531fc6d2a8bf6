#include "conformal/auto_refine.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "conformal/generalized_cauchy.hpp"

namespace deform {
namespace {

BoundarySystem solve_on(const Cage& cage, const Eigen::VectorXi& singular, RefineOptions::Mode mode, int pieces,
                        int levels, const RefineOptions& opt, const BoundaryData& data) {
  BoundarySystem b;
  b.refined = refine_cage(cage, singular, mode, pieces, levels, opt.ratio, opt.corners);
  b.samples = sample_pieces(b.refined, opt.samples);
  b.coords = generalized_cauchy(b.refined, b.samples.w);
  b.hilbert = factor_hilbert(b.coords, b.samples.weight);
  b.data = data(b.refined, b.samples);
  b.solution = hilbert_solve(b.hilbert, b.data);
  RefinementReport& r = b.report;
  r.mode = mode == RefineOptions::Mode::graded ? "graded" : "uniform";
  r.pieces = pieces;
  r.levels = mode == RefineOptions::Mode::graded ? levels : 0;
  r.r = static_cast<int>(b.refined.z.size());
  r.p = static_cast<int>(b.refined.singular.size());
  r.s = b.refined.functions;
  r.k = static_cast<int>(b.samples.w.size());
  r.residual = boundary_residual(b.coords, b.samples.weight, b.solution, b.data);
  return b;
}

}  // namespace

BoundarySystem build_boundary_system(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt,
                                     const BoundaryData& data) {
  const int n = static_cast<int>(cage.z.size());
  if (opt.mode != RefineOptions::Mode::automatic)
    return solve_on(cage, singular, opt.mode, opt.pieces > 0 ? opt.pieces : 4 * n, opt.levels, opt, data);

  struct Candidate {
    RefineOptions::Mode mode;
    int pieces, levels, s;
  };
  std::vector<Candidate> cand;
  for (int mult : {1, 2, 4, 8, 16, 32, 64}) {
    const int pieces = mult * n;
    for (int levels : {0, 4, 8, 12}) {
      const auto mode = levels == 0 ? RefineOptions::Mode::uniform : RefineOptions::Mode::graded;
      const RefinedCage rc = refine_cage(cage, singular, mode, pieces, levels, opt.ratio, opt.corners);
      if (rc.functions <= opt.max_functions) cand.push_back({mode, pieces, levels, rc.functions});
    }
  }
  if (cand.empty()) cand.push_back({RefineOptions::Mode::uniform, n, 0, 0});
  std::stable_sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.s < b.s; });
  BoundarySystem best;
  bool have = false;
  std::string tried;
  for (const Candidate& c : cand) {
    BoundarySystem b = solve_on(cage, singular, c.mode, c.pieces, c.levels, opt, data);
    char line[160];
    std::snprintf(line, sizeof line, "%s%s %d %d s=%d %.3g", tried.empty() ? "" : "; ", b.report.mode.c_str(),
                  c.pieces, b.report.levels, b.report.s, b.report.residual);
    tried += line;
    const bool better = !have || b.report.residual < best.report.residual;
    if (better) {
      best = std::move(b);
      have = true;
    }
    if (best.report.residual <= opt.tolerance) break;
  }
  best.report.tolerance = opt.tolerance;
  best.report.met = best.report.residual <= opt.tolerance;
  best.report.tried = tried;
  return best;
}

}  // namespace deform
