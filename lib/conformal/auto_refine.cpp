#include "conformal/auto_refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "conformal/generalized_cauchy.hpp"

namespace deform {
namespace {

// The candidate families of the automatic mode: uniform, and graded with 4, 8 or 12 levels.
constexpr int kFamilies = 4;
// Grading 4 levels deeper counts as paying only if, at equal pieces, the residual is smaller by this factor.
constexpr double kClearGain = 1.25;
// A family stops once its extrapolated residual at its largest candidate exceeds the tolerance by
// more than this factor (the extrapolation is a local rate and can be pessimistic by about this much).
constexpr double kPredictionMargin = 2;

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

/// One refinement the automatic mode may try.
struct Candidate {
  RefineOptions::Mode mode;
  int pieces, levels, family, s;
};
constexpr int kFamilyLevels[kFamilies] = {0, 4, 8, 12};  // family f grades kFamilyLevels[f] levels (0: uniform)

/// Every refinement of 1..64 n pieces in every family within opt.max_functions, by increasing s
/// (stable: by pieces, then family, at equal s); the n-piece uniform one if none fits.
std::vector<Candidate> refinement_candidates(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt) {
  const int n = static_cast<int>(cage.z.size());
  std::vector<Candidate> cand;
  for (int mult : {1, 2, 4, 8, 16, 32, 64}) {
    const int pieces = mult * n;
    for (int f = 0; f < kFamilies; ++f) {
      const auto mode = f == 0 ? RefineOptions::Mode::uniform : RefineOptions::Mode::graded;
      const RefinedCage rc = refine_cage(cage, singular, mode, pieces, kFamilyLevels[f], opt.ratio, opt.corners);
      if (rc.functions <= opt.max_functions) cand.push_back({mode, pieces, kFamilyLevels[f], f, rc.functions});
    }
  }
  if (cand.empty()) cand.push_back({RefineOptions::Mode::uniform, n, 0, 0, 0});
  std::stable_sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.s < b.s; });
  return cand;
}

/// How one family of candidates has fared.
struct Family {
  int solved = 0;         // candidates solved
  double residual = 0;    // the last one's residual
  double gain = 0;        // and its gain over the one before (0: first)
  std::string stopped;    // why its larger candidates are skipped (empty: still tried)
};

/// After candidate c of family F solved to residual res: whether the family stops (F.stopped set),
/// and its record updated. solved holds every (family, pieces) residual so far, c's included;
/// largest is the pieces of c's family's largest candidate.
void update_family(Family& F, const Candidate& c, double res, const std::map<std::pair<int, int>, double>& solved,
                   int largest, const RefineOptions& opt) {
  char line[200];
  // rule 1: grading deeper must pay at equal pieces
  if (c.family > 0) {
    const auto shallower = solved.find({c.family - 1, c.pieces});
    if (shallower != solved.end() && res * kClearGain > shallower->second) {
      std::snprintf(line, sizeof line, "%d levels no better than %d at %d pieces", c.levels,
                    kFamilyLevels[c.family - 1], c.pieces);
      F.stopped = line;
    }
  }
  // rule 2: once a family's gain per doubling of pieces has stopped growing (from its fourth
  // candidate on: the first doublings are pre-asymptotic, their gains erratic), its last gain,
  // extrapolated to its largest candidate, must come within kPredictionMargin of the tolerance
  const double gain = F.solved > 0 ? std::max(F.residual / res, 1.0) : 0.0;
  if (F.stopped.empty() && F.solved >= 3 && gain <= F.gain && c.pieces < largest) {
    const double predicted = res * std::pow(gain, -std::log2(double(largest) / c.pieces));
    if (predicted > kPredictionMargin * opt.tolerance) {
      std::snprintf(line, sizeof line, "predicted %.2g at %d pieces", predicted, largest);
      F.stopped = line;
    }
  }
  F.gain = gain;
  ++F.solved;
  F.residual = res;
}

}  // namespace

BoundarySystem build_boundary_system(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt,
                                     const BoundaryData& data) {
  const int n = static_cast<int>(cage.z.size());
  if (opt.mode != RefineOptions::Mode::automatic)
    return solve_on(cage, singular, opt.mode, opt.pieces > 0 ? opt.pieces : 4 * n, opt.levels, opt, data);
  const std::vector<Candidate> cand = refinement_candidates(cage, singular, opt);
  int largest[kFamilies] = {0, 0, 0, 0};  // pieces of each family's largest candidate
  for (const Candidate& c : cand) largest[c.family] = std::max(largest[c.family], c.pieces);
  Family fam[kFamilies];
  std::map<std::pair<int, int>, double> solved;  // (family, pieces) -> residual
  BoundarySystem best;
  bool have = false;
  std::string tried;
  char line[200];
  for (const Candidate& c : cand) {
    Family& F = fam[c.family];
    if (!F.stopped.empty()) {
      std::snprintf(line, sizeof line, "%s%s %d %d s=%d skipped (%s)", tried.empty() ? "" : "; ",
                    c.family ? "graded" : "uniform", c.pieces, c.levels, c.s, F.stopped.c_str());
      tried += line;
      continue;
    }
    BoundarySystem b = solve_on(cage, singular, c.mode, c.pieces, c.levels, opt, data);
    const double res = b.report.residual;
    std::snprintf(line, sizeof line, "%s%s %d %d s=%d %.3g", tried.empty() ? "" : "; ", b.report.mode.c_str(),
                  c.pieces, b.report.levels, b.report.s, res);
    tried += line;
    if (!have || res < best.report.residual) {
      best = std::move(b);
      have = true;
    }
    if (best.report.residual <= opt.tolerance) break;
    solved[{c.family, c.pieces}] = res;
    update_family(F, c, res, solved, largest[c.family], opt);
  }
  best.report.tolerance = opt.tolerance;
  best.report.met = best.report.residual <= opt.tolerance;
  best.report.tried = tried;
  return best;
}

RefinementSize largest_refinement(const Cage& cage, const Eigen::VectorXi& singular, const RefineOptions& opt) {
  const int n = static_cast<int>(cage.z.size());
  RefinementSize size;
  RefinedCage rc;
  if (opt.mode != RefineOptions::Mode::automatic) {
    rc = refine_cage(cage, singular, opt.mode, opt.pieces > 0 ? opt.pieces : 4 * n, opt.levels, opt.ratio, opt.corners);
  } else {
    const std::vector<Candidate> cand = refinement_candidates(cage, singular, opt);
    const Candidate& c = cand.back();  // by increasing s; the fallback alone has s = 0
    size.within_max = c.s > 0;
    rc = refine_cage(cage, singular, c.mode, c.pieces, c.levels, opt.ratio, opt.corners);
    size.smallest = size.within_max ? cand.front().s : rc.functions;
  }
  size.s = rc.functions;
  size.k = double(rc.z.size()) * double(opt.samples);
  if (size.smallest == 0) size.smallest = size.s;
  return size;
}

double boundary_system_bytes(const RefinementSize& size) { return 6.0 * 16.0 * size.k * double(size.s); }

}  // namespace deform
