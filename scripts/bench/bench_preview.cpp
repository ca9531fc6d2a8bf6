// Preview rendering (issue 18): a 2048 x 2048 Gouraud preview of the armadillo (52k faces) rendered
// and written as PNG, side by side with the OBJ write of the same frame (its baseline: what a frame
// costs already). Median wall times of `repeats` runs; also the render alone and with edges.
//
//   bench_preview [repeats=7] [scratch folder=/tmp]
#include <cstdio>
#include <string>
#include <vector>

#include <filesystem>

#include "armadillo_rig.hpp"
#include "bench_clock.hpp"
#include "core/parallel.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/obj_writer.hpp"
#include "preview/camera.hpp"
#include "preview/render_mesh.hpp"

using namespace deform;

namespace {
/// Median wall and CPU (all threads) milliseconds of `repeats` calls.
struct Timing {
  double wall = 0, cpu = 0;
};
template <typename F>
Timing median_ms(int repeats, F&& f) {
  std::vector<double> w, c;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = ::bench::now(), c0 = ::bench::cpu_now();
    f();
    w.push_back(1e3 * (::bench::now() - t0));
    c.push_back(1e3 * (::bench::cpu_now() - c0));
  }
  return {::bench::median(w), ::bench::median(c)};
}
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  const std::string scratch = argc > 2 ? argv[2] : "/tmp";
  MeshReadOptions ro;
  ro.check = false;
  // out/data's copy (data-gen/debian_data.sh), else extracted from libcgal-dev's data.
  std::string file = DEFORM_DATA "/../out/data/armadillo.off";
  if (!std::filesystem::exists(file)) file = deform::bench::extract_armadillo();
  if (file.empty()) {
    std::fprintf(stderr, "bench_preview: no armadillo.off (run data-gen/debian_data.sh)\n");
    return 1;
  }
  const TriMesh m = read_mesh(file, ro);
  CameraView view;
  view.azimuth = 30;
  view.elevation = 15;
  const Camera cam = frame_box(m.V.colwise().minCoeff(), m.V.colwise().maxCoeff(), 2048, 2048, view);
  PreviewOptions opt;
  const std::string png = scratch + "/deform_bench_preview.png", obj = scratch + "/deform_bench_preview.obj";
  write_png(png, render_mesh(m, cam, opt));  // loads the plugin once, outside the timings
  const Timing render = median_ms(repeats, [&] { render_mesh(m, cam, opt); });
  PreviewOptions edged = opt;
  edged.edges = true;
  const Timing render_edges = median_ms(repeats, [&] { render_mesh(m, cam, edged); });
  const Timing preview = median_ms(repeats, [&] { write_png(png, render_mesh(m, cam, opt)); });
  const Timing obj_write = median_ms(repeats, [&] { write_obj(obj, m.V, m.F); });
  std::remove(png.c_str());
  std::remove(obj.c_str());
  std::printf("| step | data | median wall | median CPU (all threads) | notes |\n|---|---|---|---|---|\n");
  std::printf("| render_mesh 2048x2048 Gouraud | armadillo, %ld V, %ld F | %.1f ms | %.1f ms | %d threads |\n",
              static_cast<long>(m.V.rows()), static_cast<long>(m.F.rows()), render.wall, render.cpu, thread_count());
  std::printf("| render_mesh with edges | same | %.1f ms | %.1f ms | |\n", render_edges.wall, render_edges.cpu);
  std::printf("| render + write_png (a frame's preview) | same | %.1f ms | %.1f ms | preview / OBJ write: %.2f wall, %.2f CPU |\n",
              preview.wall, preview.cpu, preview.wall / obj_write.wall, preview.cpu / obj_write.cpu);
  std::printf("| write_obj of the same frame (baseline) | same | %.1f ms | %.1f ms | format + write + rename |\n", obj_write.wall,
              obj_write.cpu);
  return 0;
}
