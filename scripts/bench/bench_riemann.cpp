// The Riemann map where it crowds (issue 9, thesis 4.10), side by side in one run:
//  eq. 4.9:  f = (z - z0) exp(g) evaluated directly, g's Dirichlet fit as solve_riemann's step 1
//            (the method before conformal/riemann_map.hpp took the log derivative);
//  log f':   solve_riemann + riemann_points_log_derivative (h = log f', boundary on the circle,
//            anchored integrals);
//  hybrid:   solve_riemann + riemann_points (eq. 4.9 blended in where the map does not crowd).
// On the job's own triangulation (CGAL, its "density"): folded triangles (det < 0, as the report's
// "folds"), the smallest |f'| at the shape points (cage corners excluded, where f' -> 0 or infinity
// by the corner's angle), the fits' residuals, the boundary's distance from the unit circle, and the
// time (median of 3).
// Usage: bench_riemann [job.json ...]  (default: configs/horse-riemann.json); prints markdown rows.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "conformal/riemann_map.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using cd = std::complex<double>;

namespace {

struct Figures {
  int folds = 0;
  double min_fprime = 0, residual = 0, residual2 = 0, off_circle = 0, seconds = 0;
};

int count_folds(const PlanarMesh& pm, const Eigen::VectorXcd& f) {
  int folds = 0;
  for (long t = 0; t < pm.F.rows(); ++t) {
    const cd a = f[pm.F(t, 0)], b = f[pm.F(t, 1)], c = f[pm.F(t, 2)];
    if (std::imag(std::conj(b - a) * (c - a)) < 0) ++folds;
  }
  return folds;
}

/// min over the points that are not cage vertices
double min_away_from_corners(const PlanarMesh& pm, const Cage& cage, const Eigen::VectorXd& d) {
  double m = 1e300;
  for (long i = 0; i < d.size(); ++i) {
    bool corner = false;
    for (long j = 0; j < cage.z.size(); ++j) corner = corner || std::abs(pm.z[i] - cage.z[j]) < 1e-9;
    if (!corner) m = std::min(m, d[i]);
  }
  return m;
}

double off_circle(const PlanarMesh& pm, const Cage& cage, const Eigen::VectorXcd& f) {
  // boundary points of the triangulation: on a cage edge
  double off = 0;
  const long n = cage.z.size();
  for (long i = 0; i < pm.z.size(); ++i)
    for (long j = 0; j < n; ++j) {
      const cd a = cage.z[j], E = cage.z[(j + 1) % n] - a;
      const double t = std::real((pm.z[i] - a) / E);
      if (t >= 0 && t <= 1 && std::abs(pm.z[i] - (a + t * E)) < 1e-9) {
        off = std::max(off, std::abs(std::abs(f[i]) - 1));
        break;
      }
    }
  return off;
}

Figures eq49(const Cage& cage, cd c, const RefineOptions& opt, const PlanarMesh& pm) {
  Figures out;
  std::vector<double> t;
  Eigen::VectorXcd f, g, gp;
  BoundarySystem b;
  for (int rep = 0; rep < 3; ++rep) {
    const double t0 = bench::now();
    b = build_boundary_system(cage, Eigen::VectorXi(), opt, [&](const RefinedCage&, const BoundaryQuadrature& q) {
      Eigen::MatrixXd u(q.w.size(), 1);
      for (long i = 0; i < q.w.size(); ++i) u(i, 0) = -std::log(std::abs(q.w[i] - c));
      return u;
    });
    Eigen::VectorXcd coef = b.solution.col(0);
    Eigen::VectorXcd c1(1);
    c1[0] = c;
    coef.array() -= cd(0, (generalized_cauchy(b.refined, c1) * coef)[0].imag());
    g = generalized_cauchy(b.refined, pm.z) * coef;
    f = (pm.z.array() - c) * g.array().exp();
    t.push_back(bench::now() - t0);
    gp = generalized_cauchy_d1(b.refined, pm.z) * coef;
  }
  Eigen::VectorXd d(pm.z.size());
  for (long i = 0; i < d.size(); ++i) d[i] = std::abs(std::exp(g[i]) * (1.0 + (pm.z[i] - c) * gp[i]));
  out.folds = count_folds(pm, f);
  out.min_fprime = min_away_from_corners(pm, cage, d);
  out.residual = b.report.residual;
  out.off_circle = off_circle(pm, cage, f);
  out.seconds = bench::median(t);
  return out;
}

Figures log_derivative(const Cage& cage, cd c, const RefineOptions& opt, const PlanarMesh& pm, double* integrated_off,
                       bool hybrid, double* direct_share, double* blended_share, double* blend_error) {
  Figures out;
  std::vector<double> t;
  Eigen::VectorXcd f;
  RiemannSolution sol;
  for (int rep = 0; rep < 3; ++rep) {
    const double t0 = bench::now();
    sol = solve_riemann(cage, c, opt);
    f = hybrid ? riemann_points(sol, pm.z) : riemann_points_log_derivative(sol, pm.z);
    t.push_back(bench::now() - t0);
  }
  const Eigen::VectorXd w = riemann_blend_weight(sol, pm.z);
  *direct_share = (w.array() == 1.0).cast<double>().mean();
  *blended_share = (w.array() > 0.0).cast<double>().mean();
  *blend_error = std::max(sol.direct_error, sol.boundary_modulus_error);
  out.folds = count_folds(pm, f);
  out.min_fprime = min_away_from_corners(pm, cage, riemann_derivative_modulus(sol, pm.z));
  out.residual = sol.report.residual;
  out.residual2 = sol.derivative_report.residual;
  out.off_circle = off_circle(pm, cage, f);
  *integrated_off = sol.boundary_modulus_error;
  out.seconds = bench::median(t);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> jobs;
  for (int i = 1; i < argc; ++i) jobs.push_back(argv[i]);
  if (jobs.empty()) jobs.push_back("configs/horse-riemann.json");
  std::printf("| job | method | triangles | folds | min \\|f'\\| (per px, corners excluded) | residual u (eq. 4.9) | "
              "residual arg f' | max \\|\\|f\\| - 1\\| at boundary points | solve + map (median of 3) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : jobs) {
    std::ifstream in(path);
    if (!in) {
      std::fprintf(stderr, "bench_riemann: cannot read %s\n", path.c_str());
      return 2;
    }
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto& pts = j["cage"]["points"];
    Eigen::VectorXcd z(static_cast<long>(pts.size()));
    for (size_t i = 0; i < pts.size(); ++i) z[static_cast<long>(i)] = cd(pts[i][0].get<double>(), pts[i][1].get<double>());
    Cage cage = make_cage(z, path);
    if (signed_area(cage.z) < 0) cage = make_cage(cage.z.reverse().eval(), path);
    const cd c(j["centre"][0].get<double>(), j["centre"][1].get<double>());
    RefineOptions opt;
    if (j.contains("refine") && j["refine"].is_object()) {
      const auto& r = j["refine"];
      const std::string mode = r.value("mode", "automatic");
      opt.mode = mode == "uniform" ? RefineOptions::Mode::uniform
                 : mode == "graded" ? RefineOptions::Mode::graded : RefineOptions::Mode::automatic;
      opt.pieces = r.value("pieces", 0);
      opt.levels = r.value("levels", opt.levels);
    }
    opt.samples = j.value("samples", opt.samples);
    const PlanarMesh pm = triangulate_cage(cage, j.value("density", 8.0));
    const Figures a = eq49(cage, c, opt, pm);
    double integrated_off = 0;
    double share = 0, blended = 0, E = 0;
    const Figures b = log_derivative(cage, c, opt, pm, &integrated_off, false, &share, &blended, &E);
    const Figures h = log_derivative(cage, c, opt, pm, &integrated_off, true, &share, &blended, &E);
    std::printf("| %s | eq. 4.9 direct | %ld | %d | %.3g | %.3g | - | %.3g | %.2f s |\n", path.c_str(),
                static_cast<long>(pm.F.rows()), a.folds, a.min_fprime, a.residual, a.off_circle, a.seconds);
    std::printf("| %s | log f' (riemann_map.hpp) | %ld | %d | %.3g | %.3g | %.3g | %.3g (integrated f' along the boundary: %.3g) | %.2f s |\n",
                path.c_str(), static_cast<long>(pm.F.rows()), b.folds, b.min_fprime, b.residual, b.residual2,
                b.off_circle, integrated_off, b.seconds);
    std::printf("| %s | hybrid (riemann_points; E = %.3g; eq. 4.9 alone at %.1f%% of the points, blended in at %.1f%%) | %ld | %d | %.3g | %.3g | %.3g | %.3g | %.2f s |\n",
                path.c_str(), E, 100 * share, 100 * blended, static_cast<long>(pm.F.rows()), h.folds, h.min_fprime, h.residual, h.residual2,
                h.off_circle, h.seconds);
  }
  return 0;
}
