// Planar benchmarks (thesis 3.4): precompute for m = 15,000 points and n = 150 cage vertices
// (Cauchy-Green + Szegő, thesis: "less than 10 seconds"), per-frame mapping g = K c for m = 250,000,
// n = 272 in double and float against a measured memory bandwidth, and MLS over a 2000 x 2000 grid
// with 64 controls. Prints markdown table rows with medians over repeats.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "planar/cage.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/map_points.hpp"
#include "planar/mls.hpp"
#include "planar/szego.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using cd = std::complex<double>;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class F>
double median_time(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = now();
    f();
    t.push_back(now() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// A wavy star-shaped cage of n vertices, radius about `r` pixels, counter-clockwise.
Cage wavy_cage(int n, double r) {
  Eigen::VectorXcd z(n);
  for (int j = 0; j < n; ++j) {
    const double t = 2 * M_PI * j / n;
    z[j] = cd(r, r) + r * (0.8 + 0.15 * std::sin(5 * t) + 0.05 * std::cos(13 * t)) * std::exp(cd(0, t));
  }
  return make_cage(z, "bench");
}

/// m points inside the cage (rejection sampling, fixed seed).
Eigen::VectorXcd inside_points(const Cage& cage, long m) {
  std::mt19937 rng(1);
  const double x0 = cage.z.real().minCoeff(), x1 = cage.z.real().maxCoeff();
  const double y0 = cage.z.imag().minCoeff(), y1 = cage.z.imag().maxCoeff();
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  Eigen::VectorXcd out(m);
  long k = 0;
  while (k < m) {
    Eigen::VectorXcd batch(4096);
    for (auto& p : batch) p = cd(ux(rng), uy(rng));
    const auto in = inside_cage(cage, batch);
    for (long i = 0; i < batch.size() && k < m; ++i)
      if (in[i]) out[k++] = batch[i];
  }
  return out;
}

/// Streaming read of `bytes` bytes of `data` on all threads (fixed chunks); returns a checksum so
/// the loads are not optimized away.
double stream_read(const double* data, long count) {
  const long chunks = 64;
  std::vector<double> part(chunks);
  parallel_for(chunks, 1, [&](long b, long e) {
    for (long c = b; c < e; ++c) {
      const long i0 = count * c / chunks, i1 = count * (c + 1) / chunks;
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      long i = i0;
      for (; i + 4 <= i1; i += 4) {
        s0 += data[i];
        s1 += data[i + 1];
        s2 += data[i + 2];
        s3 += data[i + 3];
      }
      for (; i < i1; ++i) s0 += data[i];
      part[c] = s0 + s1 + s2 + s3;
    }
  });
  double s = 0;
  for (double v : part) s += v;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  // optional argument: precompute | map | mls (default: all three)
  const std::string only = argc > 1 ? argv[1] : "";
  auto want = [&](const char* part) { return only.empty() || only == part; };
  std::printf("| benchmark | size | median | notes |\n|---|---|---|---|\n");
  const int threads = thread_count();

  if (want("precompute")) {  // precompute: Cauchy-Green coordinates of the shape points, Szegő matrix, their product
    const Cage cage = wavy_cage(150, 300);
    const Eigen::VectorXcd pts = inside_points(cage, 15000);
    Eigen::MatrixXcd G;
    std::clock_t c0 = std::clock();
    const double t_cg = median_time(5, [&] { G = cauchy_green(cage, pts); });
    const double cpu_cg = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / 5;
    Eigen::MatrixXcd M;
    const double t_sz = median_time(5, [&] { M = szego_matrix(cage, 16); });
    c0 = std::clock();
    const double t_all = median_time(3, [&] { G = cauchy_green(cage, pts) * szego_matrix(cage, 16); });
    const double cpu_all = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / 3;
    std::printf("| planar precompute Cauchy-Green | m=15000 n=150 | %.3f s | %d threads, %.3f s CPU |\n", t_cg, threads, cpu_cg);
    std::printf("| planar precompute Szegő M (k=16n samples, COD) | n=150 | %.3f s | |\n", t_sz);
    std::printf("| planar precompute Cauchy-Green + Szegő (K M) | m=15000 n=150 | %.3f s | %.3f s CPU; thesis: under 10 s |\n", t_all, cpu_all);
    const PlanarMesh mesh = triangulate_cage(cage, 4.4);
    const double t_mesh = median_time(3, [&] { triangulate_cage(cage, 4.4); });
    std::printf("| planar triangulate_cage (CGAL) | %ld vertices, %ld faces | %.3f s | max edge 4.4 px |\n",
                static_cast<long>(mesh.z.size()), static_cast<long>(mesh.F.rows()), t_mesh);
  }

  if (want("map")) {  // per-frame mapping, m = 250,000, n = 272
    const Cage cage = wavy_cage(272, 500);
    const Eigen::VectorXcd pts = inside_points(cage, 250000);
    const double t0 = now();
    const Eigen::MatrixXcd K = cauchy_green(cage, pts);
    const double t_k = now() - t0;
    Eigen::VectorXcd f = cage.z;
    for (long j = 0; j < f.size(); ++j) f[j] += cd(20 * std::sin(0.3 * j), 15 * std::cos(0.7 * j));
    Eigen::VectorXcd g;
    const double t_d = median_time(21, [&] { g = map_points(K, f); });
    const double bytes_d = static_cast<double>(K.size()) * sizeof(cd);
    volatile double sink = 0;
    const double t_bw = median_time(21, [&] { sink = sink + stream_read(reinterpret_cast<const double*>(K.data()), K.size() * 2); });
    const double bw = bytes_d / t_bw;
    const Eigen::MatrixXcf Kf = K.cast<std::complex<float>>();
    const Eigen::VectorXcf ff = f.cast<std::complex<float>>();
    Eigen::VectorXcf gf;
    const double t_f = median_time(21, [&] { gf = map_points(Kf, ff); });
    const double bytes_f = bytes_d / 2;
    const double t_bwf = median_time(21, [&] { sink = sink + stream_read(reinterpret_cast<const double*>(Kf.data()), Kf.size()); });
    const double err = (gf.cast<cd>() - g).cwiseAbs().maxCoeff();
    double extent = 0;
    for (long i = 0; i < g.size(); ++i) extent = std::max(extent, std::abs(g[i]));
    std::printf("| planar coordinates for the mapping test | m=250000 n=272 | %.3f s | one-off, K = %.2f GB |\n", t_k, bytes_d / 1e9);
    std::printf("| planar memory bandwidth (streaming read of K) | %.2f GB | %.4f s | %.2f GB/s |\n", bytes_d / 1e9, t_bw, bw / 1e9);
    std::printf("| planar map_points double | m=250000 n=272 | %.4f s | %.2f GB/s = %.2fx the streaming read time |\n",
                t_d, bytes_d / t_d / 1e9, t_d / t_bw);
    std::printf("| planar memory bandwidth (streaming read of K float) | %.2f GB | %.4f s | %.2f GB/s |\n", bytes_f / 1e9, t_bwf, bytes_f / t_bwf / 1e9);
    std::printf("| planar map_points float | m=250000 n=272 | %.4f s | %.2f GB/s = %.2fx the streaming read time; max error %.3g px (coordinates up to %.0f px) |\n",
                t_f, bytes_f / t_f / 1e9, t_f / t_bwf, err, extent);
  }

  if (want("mls")) {  // MLS similarity over a 2000 x 2000 image grid, 64 controls
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 2000);
    Eigen::VectorXcd p(64), q(64);
    for (int i = 0; i < 64; ++i) {
      p[i] = cd(u(rng), u(rng));
      q[i] = p[i] + cd(u(rng) / 40 - 25, u(rng) / 40 - 25);
    }
    Eigen::VectorXcd out;
    const std::clock_t c0 = std::clock();
    const double t = median_time(5, [&] { out = mls_warp_grid(p, q, cd(0, 0), 1.0, 2000, 2000); });
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / 5;
    std::printf("| planar MLS similarity warp | 2000x2000 points, 64 controls | %.3f s | %d threads, %.3f s CPU per run (all threads); a NumPy implementation: 65 s |\n",
                t, threads, cpu);
  }
  return 0;
}
