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
template <typename F>
double median_ms(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = bench::now();
    f();
    t.push_back(1e3 * (bench::now() - t0));
  }
  return bench::median(t);
}
}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 7;
  const std::string scratch = argc > 2 ? argv[2] : "/tmp";
  MeshReadOptions ro;
  ro.check = false;
  // out/data's copy (data-gen/debian_data.sh), else extracted from libcgal-dev's data.
  std::string file = DEFORM_DATA "/../out/data/armadillo.off";
  if (!std::filesystem::exists(file)) file = bench::extract_armadillo();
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
  const double render = median_ms(repeats, [&] { render_mesh(m, cam, opt); });
  PreviewOptions edged = opt;
  edged.edges = true;
  const double render_edges = median_ms(repeats, [&] { render_mesh(m, cam, edged); });
  const double preview = median_ms(repeats, [&] { write_png(png, render_mesh(m, cam, opt)); });
  const double obj_write = median_ms(repeats, [&] { write_obj(obj, m.V, m.F); });
  std::remove(png.c_str());
  std::remove(obj.c_str());
  std::printf("| step | data | median | notes |\n|---|---|---|---|\n");
  std::printf("| render_mesh 2048x2048 Gouraud | armadillo, %ld V, %ld F | %.1f ms | %d threads |\n", static_cast<long>(m.V.rows()),
              static_cast<long>(m.F.rows()), render, thread_count());
  std::printf("| render_mesh with edges | same | %.1f ms | |\n", render_edges);
  std::printf("| render + write_png (preview of a frame) | same | %.1f ms | ratio preview / OBJ write %.2f |\n", preview,
              preview / obj_write);
  std::printf("| write_obj of the same frame (baseline) | same | %.1f ms | format + write + rename |\n", obj_write);
  return 0;
}
