// Whole-frame cost of a planar image warp: rasterize + sample (warp_image) and the EXR write, for a
// 2048 x 2048 output and ~100k triangles (target: under 0.5 s on 2 cores). Prints markdown rows of
// medians over repeats.
//
//   bench_raster [repeats=5] [scratch folder=/tmp]
//
// Columns: wall-clock medians, and the process CPU time (all threads) of the warp and of the EXR write,
// which stays meaningful when other jobs share the cores. The output frame is reused between repeats
// (warp_image_into), as a frame sequence does. BENCH_MALLOPT=1 makes glibc keep freed large blocks
// (M_MMAP_THRESHOLD/M_TRIM_THRESHOLD = 1 GB) to show what fresh-page faults cost.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "core/parallel.hpp"
#include "raster/exr_write.hpp"
#include "raster/image.hpp"
#include "raster/mip_sampler.hpp"
#include "raster/warp_image.hpp"

using namespace deform;

namespace {
using bench::cpu_now;
using bench::median;
using bench::now;

// n x n cells over [0,w] x [0,h], two triangles each.
void grid(double w, double h, int n, Eigen::MatrixXd& V, Eigen::MatrixXi& F) {
  V.resize((n + 1) * (n + 1), 2);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) V.row(j * (n + 1) + i) << w * i / n, h * j / n;
  F.resize(2 * n * n, 3);
  for (int j = 0, f = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      F.row(f++) << a, b, d;
      F.row(f++) << a, d, c;
    }
}

// A smooth non-affine map of the source rectangle into the 2048 frame: a swirl about the centre
// (per-triangle Jacobians differ, rotation up to 1.2 rad), scaled to fill ~80% of the frame.
Eigen::MatrixXd swirl(const Eigen::MatrixXd& V, double w, double h, double frame) {
  Eigen::MatrixXd D(V.rows(), 2);
  const double s = 0.8 * frame / std::max(w, h);
  for (int i = 0; i < V.rows(); ++i) {
    const double x = (V(i, 0) - w / 2) * s, y = (V(i, 1) - h / 2) * s, r = std::hypot(x, y);
    const double a = 1.2 * std::exp(-r / (0.25 * frame));
    D(i, 0) = frame / 2 + std::cos(a) * x - std::sin(a) * y;
    D(i, 1) = frame / 2 + std::sin(a) * x + std::cos(a) * y;
  }
  return D;
}
}  // namespace

int main(int argc, char** argv) {
  if (std::getenv("BENCH_MALLOPT")) {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  }
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const std::string dir = argc > 2 ? argv[2] : std::filesystem::temp_directory_path().string();
  const std::string skimage = "/usr/lib/python3/dist-packages/skimage/data/";
  const int frame = 2048, cells = 224;  // 2 * 224^2 = 100,352 triangles

  struct Case {
    std::string name;
    Image src;
  };
  std::vector<Case> cases;
  cases.push_back({"astronaut 512^2 magnified", read_image(skimage + "astronaut.png")});
  {  // a 4096^2 source (astronaut repeated 8 x 8) so that the map minifies and the pyramid filters
    const Image a = read_image(skimage + "astronaut.png");
    Image big(4096, 4096);
    for (int y = 0; y < 4096; ++y)
      for (int x = 0; x < 4096; ++x) std::copy_n(a.pixel(x % a.width, y % a.height), 4, big.pixel(x, y));
    cases.push_back({"tiled 4096^2 minified", std::move(big)});
  }

  std::printf(
      "| case | threads | exr | triangles | output | N | pyramid ms | warp ms | exr ms | warp+exr ms | warp "
      "cpu ms | exr cpu ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    Eigen::MatrixXd V;
    Eigen::MatrixXi F;
    grid(c.src.width, c.src.height, cells, V, F);
    const Eigen::MatrixXd D = swirl(V, c.src.width, c.src.height, frame);
    WarpOptions opt;
    opt.width = opt.height = frame;
    for (int threads : {1, 2}) {
      for (const char* compression : {"zip", "zip:1"}) {
        set_thread_count(threads);
        std::vector<double> tp, tw, te, tt, cw, ce;
        Image out;  // reused across frames, as a frame sequence does (warp_image_into)
        for (int r = 0; r < repeats; ++r) {
          double t0 = now();
          const MipPyramid mip = build_mip_pyramid(c.src);
          double t1 = now(), c1 = cpu_now();
          warp_image_into(mip, V, D, F, opt, out);
          double t2 = now(), c2 = cpu_now();
          ExrOptions eo;
          eo.crop_transparent = true;
          eo.compression = compression;
          write_exr(dir + "/bench_raster.exr", out, eo);
          double t3 = now(), c3 = cpu_now();
          tp.push_back(t1 - t0), tw.push_back(t2 - t1), te.push_back(t3 - t2), tt.push_back(t3 - t1);
          cw.push_back(c2 - c1), ce.push_back(c3 - c2);
        }
        std::printf("| %s | %d | %s | %ld | %dx%d | %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n",
                    c.name.c_str(), threads, compression, static_cast<long>(F.rows()), frame, frame,
                    opt.supersamples, 1e3 * median(tp), 1e3 * median(tw), 1e3 * median(te), 1e3 * median(tt),
                    1e3 * median(cw), 1e3 * median(ce));
        std::fflush(stdout);
      }
    }
  }
  std::filesystem::remove(dir + "/bench_raster.exr");
  return 0;
}
