// Convergence of the Riemann map where it crowds (issue 19): boundary_modulus_error (how far the
// integrated f' lands from the unit circle), the two fits' residuals, s and the solve time for a list
// of refinements of one job's cage, side by side in one run.
// Usage: bench_riemann_refine job.json MODE:PIECES[:LEVELS[:SAMPLES]] ...  (MODE uniform | graded);
// prints markdown rows.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "conformal/riemann_map.hpp"

using namespace deform;
using cd = std::complex<double>;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_riemann_refine job.json MODE:PIECES[:LEVELS[:SAMPLES]] ...\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& pts = j["cage"]["points"];
  Eigen::VectorXcd z(static_cast<long>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) z[static_cast<long>(i)] = cd(pts[i][0].get<double>(), pts[i][1].get<double>());
  Cage cage = make_cage(z, argv[1]);
  const cd centre(j["centre"][0].get<double>(), j["centre"][1].get<double>());
  std::printf("| refinement | s (h) | u residual | arg f' residual | boundary_modulus_error | solve s |\n|---|---|---|---|---|---|\n");
  for (int a = 2; a < argc; ++a) {
    std::string spec = argv[a];
    for (char& c : spec)
      if (c == ':') c = ' ';
    std::istringstream ss(spec);
    std::string mode;
    RefineOptions opt;
    ss >> mode >> opt.pieces;
    if (!(ss >> opt.levels)) opt.levels = 0;
    if (!(ss >> opt.samples)) opt.samples = 8;
    opt.mode = mode == "graded" ? RefineOptions::Mode::graded : RefineOptions::Mode::uniform;
    const auto t0 = std::chrono::steady_clock::now();
    const RiemannSolution sol = solve_riemann(cage, centre, opt);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("| %s | %d | %.3g | %.3g | %.3g | %.2f |\n", argv[a], sol.derivative_report.s, sol.report.residual,
                sol.derivative_report.residual, sol.boundary_modulus_error, secs);
    std::fflush(stdout);
  }
  return 0;
}
