// OBJ writer throughput (issue 4): deform's format_obj (std::to_chars, shortest round-trip doubles)
// side by side with the usual baseline, snprintf("%.17g") per number (what libigl-style writers do),
// on the human mesh; and write_obj to disk (atomic temp + rename). Prints markdown rows, medians.
//
//   bench_obj_writer [repeats=15] [scratch folder=/tmp]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "mesh/mesh_io.hpp"
#include "mesh/obj_writer.hpp"

using namespace deform;

namespace {
template <typename F>
double median_ms(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

std::string snprintf_obj(const TriMesh& m) {
  std::string s;
  s.reserve(static_cast<size_t>(m.V.rows()) * 64 + static_cast<size_t>(m.F.rows()) * 24);
  char line[128];
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const int n = std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", m.V(i, 0), m.V(i, 1), m.V(i, 2));
    s.append(line, static_cast<size_t>(n));
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int n = std::snprintf(line, sizeof line, "f %d %d %d\n", m.F(f, 0) + 1, m.F(f, 1) + 1, m.F(f, 2) + 1);
    s.append(line, static_cast<size_t>(n));
  }
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 15;
  const std::string scratch = argc > 2 ? argv[2] : "/tmp";
  const TriMesh human = read_mesh(DEFORM_DATA "/skinning/context-aware/rest.obj");
  size_t ours_bytes = 0, base_bytes = 0;
  const double ours = median_ms(repeats, [&] { ours_bytes = format_obj(human.V, human.F).size(); });
  const double base = median_ms(repeats, [&] { base_bytes = snprintf_obj(human).size(); });
  const std::string path = scratch + "/deform_bench_obj_writer.obj";
  const double disk = median_ms(repeats, [&] { write_obj(path, human.V, human.F); });
  std::remove(path.c_str());
  std::printf("| writer | data | median | throughput | notes |\n|---|---|---|---|---|\n");
  std::printf("| format_obj (to_chars) | human, %ld V, %ld F | %.2f ms | %.0f MB/s | %.2f MB, shortest round-trip |\n",
              static_cast<long>(human.V.rows()), static_cast<long>(human.F.rows()), ours, ours_bytes / ours / 1e3,
              ours_bytes / 1e6);
  std::printf("| baseline snprintf %%.17g | same | %.2f ms | %.0f MB/s | %.2f MB; ratio ours/baseline time %.2f |\n", base,
              base_bytes / base / 1e3, base_bytes / 1e6, ours / base);
  std::printf("| write_obj to %s | same | %.2f ms | %.0f MB/s | format + write + rename |\n", scratch.c_str(), disk,
              ours_bytes / disk / 1e3);
  return 0;
}
