// Conformal-map benchmarks (thesis chapter 4), side by side with a baseline in the same run:
//  precompute: the Hilbert and antiderivative systems for s ~ 200 functions and k ~ 4000 samples,
//              Householder QR (ours) beside the SVD of the same Hilbert matrix (the thesis's method:
//              "up to 15 seconds" with MKL);
//  frame:      per frame from angles to m = 250,000 mapped points (theta -> Hilbert coordinates at the
//              samples -> exp -> integration along the boundary -> antiderivative solve -> one complex
//              mat-vec), each part on its own, beside a streaming read of the coordinate matrix on the
//              same threads (the memory-bandwidth floor of the product), with CPU times and the load;
//  coefficients: the angles -> coefficients step alone on a tiny shape (to profile it);
//  lshape:     the L-shape Dirichlet problem (docs/DESIGN.md section 8) beside P1 finite elements on CGAL
//              triangulations (Eigen sparse LDLT), accuracy at 0.99+0.99i and time.
// Prints markdown table rows with medians.
#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "conformal/angle_prescription.hpp"
#include "conformal/conformal_map.hpp"
#include "conformal/dirichlet.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "core/parallel.hpp"
#include "planar/cage.hpp"
#include "bench_clock.hpp"
#include "planar/map_points.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using cd = std::complex<double>;

namespace {

using bench::cpu_now;
using bench::median;
using bench::now;

/// Medians of wall and process CPU time (all threads) over repeats.
struct Timing {
  double wall, cpu;
};
template <class F>
Timing timed(int repeats, F&& f) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const double w0 = now(), c0 = cpu_now();
    f();
    cpu.push_back(cpu_now() - c0);
    wall.push_back(now() - w0);
  }
  return {median(wall), median(cpu)};
}

/// The 1-minute load average (the machine is shared: a loaded run's wall times are inflated).
std::string load_average() {
  double l = -1;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1;
    std::fclose(f);
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", l);
  return b;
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

/// A wavy star-shaped cage of n vertices, radius about r.
Cage wavy_cage(int n, double r) {
  Eigen::VectorXcd z(n);
  for (int j = 0; j < n; ++j) {
    const double t = 2 * M_PI * j / n;
    z[j] = cd(r, r) + r * (0.8 + 0.15 * std::sin(3 * t)) * std::exp(cd(0, t));
  }
  return make_cage(z, "bench");
}

Eigen::VectorXcd inside_points(const Cage& cage, long m) {
  std::mt19937 rng(5);
  const double x0 = cage.z.real().minCoeff(), x1 = cage.z.real().maxCoeff();
  const double y0 = cage.z.imag().minCoeff(), y1 = cage.z.imag().maxCoeff();
  std::uniform_real_distribution<double> X(x0, x1), Y(y0, y1);
  Eigen::VectorXcd cand(2 * m);
  Eigen::VectorXcd out(m);
  long got = 0;
  while (got < m) {
    for (long i = 0; i < cand.size(); ++i) cand[i] = cd(X(rng), Y(rng));
    const auto in = inside_cage(cage, cand);
    for (long i = 0; i < cand.size() && got < m; ++i)
      if (in[i]) out[got++] = cand[i];
  }
  return out;
}

/// Streaming read of the coordinate matrix (the per-frame product's memory floor): four independent
/// accumulators per block so the sum vectorises, one slot per block (no shared cache lines).
double stream_read(const Eigen::MatrixXcd& K) {
  const double* p = reinterpret_cast<const double*>(K.data());
  const long count = 2 * K.size(), block = 1 << 16, blocks = (count + block - 1) / block;
  std::vector<double> part(blocks * 8, 0.0);
  parallel_for(blocks, 1, [&](long b, long e) {
    for (long q = b; q < e; ++q) {
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      const long i1 = std::min(count, (q + 1) * block);
      long i = q * block;
      for (; i + 4 <= i1; i += 4) {
        s0 += p[i];
        s1 += p[i + 1];
        s2 += p[i + 2];
        s3 += p[i + 3];
      }
      for (; i < i1; ++i) s0 += p[i];
      part[q * 8] = (s0 + s1) + (s2 + s3);
    }
  });
  double s = 0;
  for (double v : part) s += v;
  return s;
}

/// P1 finite elements for -Lap u = 0 on a triangulation, u = data on the boundary; value at p.
double fem_value(const PlanarMesh& mesh, double (*data)(cd), cd p) {
  const long nv = mesh.z.size(), nf = mesh.F.rows();
  // boundary vertices: those on an edge used by one triangle only
  std::vector<std::pair<long, long>> edges;
  edges.reserve(3 * nf);
  for (long f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      long a = mesh.F(f, e), b = mesh.F(f, (e + 1) % 3);
      if (a > b) std::swap(a, b);
      edges.emplace_back(a, b);
    }
  std::sort(edges.begin(), edges.end());
  std::vector<char> boundary(nv, 0);
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) boundary[edges[i].first] = boundary[edges[i].second] = 1;
    i = j;
  }
  std::vector<long> index(nv, -1);
  long ni = 0;
  for (long v = 0; v < nv; ++v)
    if (!boundary[v]) index[v] = ni++;
  Eigen::VectorXd u(nv);
  for (long v = 0; v < nv; ++v) u[v] = boundary[v] ? data(mesh.z[v]) : 0;
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(ni);
  for (long f = 0; f < nf; ++f) {
    const long i[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    const cd a = mesh.z[i[0]], b = mesh.z[i[1]], c = mesh.z[i[2]];
    const double area = 0.5 * std::imag(std::conj(b - a) * (c - a));
    const cd e[3] = {c - b, a - c, b - a};  // edge opposite each vertex
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) {
        const double k = std::real(std::conj(e[r]) * e[q]) / (4 * area);
        if (index[i[r]] < 0) continue;
        if (index[i[q]] >= 0)
          trip.emplace_back(index[i[r]], index[i[q]], k);
        else
          rhs[index[i[r]]] -= k * u[i[q]];
      }
  }
  Eigen::SparseMatrix<double> K(ni, ni);
  K.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
  const Eigen::VectorXd x = ldlt.solve(rhs);
  for (long v = 0; v < nv; ++v)
    if (index[v] >= 0) u[v] = x[index[v]];
  for (long f = 0; f < nf; ++f) {  // linear interpolation in the triangle holding p
    const cd a = mesh.z[mesh.F(f, 0)], b = mesh.z[mesh.F(f, 1)], c = mesh.z[mesh.F(f, 2)];
    const double d = std::imag(std::conj(b - a) * (c - a));
    const double l1 = std::imag(std::conj(p - a) * (c - a)) / d, l2 = std::imag(std::conj(b - a) * (p - a)) / d;
    if (l1 >= -1e-12 && l2 >= -1e-12 && l1 + l2 <= 1 + 1e-12)
      return (1 - l1 - l2) * u[mesh.F(f, 0)] + l1 * u[mesh.F(f, 1)] + l2 * u[mesh.F(f, 2)];
  }
  return NAN;
}

double x_squared(cd w) { return w.real() * w.real(); }

}  // namespace

int main(int argc, char** argv) {
  const std::string only = argc > 1 ? argv[1] : "";
  auto want = [&](const char* part) { return only.empty() || only == part; };
  std::printf("| benchmark | size | median | notes |\n|---|---|---|---|\n");
  const int threads = thread_count();

  // a 12-vertex wavy cage, 6 singular vertices; ~97 pieces -> s ~ 200; 40 samples per piece -> k ~ 4000
  const Cage cage = wavy_cage(12, 300);
  const Eigen::VectorXi singular = (Eigen::VectorXi(6) << 0, 2, 4, 6, 8, 10).finished();
  RefineOptions opt;
  opt.mode = RefineOptions::Mode::uniform;
  opt.pieces = 97;
  opt.samples = 40;

  if (want("precompute")) {
    Eigen::VectorXcd none(1);
    none << cage.z.mean();
    ConformalPrecompute pre;
    const std::clock_t c0 = std::clock();
    const double t = median_time(5, [&] { pre = build_conformal(cage, singular, opt, none, cage.z.mean()); });
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / 5;
    // the thesis's way for the same Hilbert matrix: an SVD pseudo-inverse (Eigen's divide-and-conquer SVD)
    const RefinedCage& rc = pre.refined;
    const BoundaryQuadrature& q = pre.samples;
    const Eigen::MatrixXcd C = generalized_cauchy(rc, q.w);
    Eigen::MatrixXd A(C.rows(), 2 * C.cols());
    for (long c = 0; c < C.cols(); ++c) {
      A.col(2 * c) = q.weight.cwiseSqrt().cwiseProduct(C.col(c).real());
      A.col(2 * c + 1) = -q.weight.cwiseSqrt().cwiseProduct(C.col(c).imag());
    }
    const double t_svd = median_time(3, [&] {
      Eigen::BDCSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
      volatile double s0 = svd.singularValues()[0];
      (void)s0;
    });
    const double t_qr = median_time(3, [&] { Eigen::HouseholderQR<Eigen::MatrixXd> qr(A); });
    std::printf("| conformal precompute (Hilbert + antiderivative QR, coordinates at the samples) | s=%d k=%d | %.3f s | "
                "%d threads, %.3f s CPU (mean); target under 1 s |\n",
                rc.functions, static_cast<int>(q.w.size()), t, threads, cpu);
    std::printf("| baseline: SVD of the same Hilbert matrix (thesis 4.8; Eigen BDCSVD) | %ld x %ld | %.3f s | Householder QR of it: "
                "%.3f s (%.1fx faster); thesis: up to 15 s with MKL |\n",
                static_cast<long>(A.rows()), static_cast<long>(A.cols()), t_svd, t_qr, t_svd / t_qr);
  }

  if (want("frame") || want("coefficients")) {
    // "coefficients": the angles -> coefficients step alone, on a tiny shape (for a profiler)
    const long m = want("frame") ? 250000 : 16;
    const Eigen::VectorXcd pts = inside_points(cage, m);
    const double t0 = now();
    const ConformalPrecompute pre = build_conformal(cage, singular, opt, pts, cage.z.mean());
    const double t_pre = now() - t0;
    Eigen::VectorXcd target = cage.z;
    for (long j = 0; j < target.size(); ++j) target[j] += cd(25 * std::sin(0.9 * j), 20 * std::cos(0.5 * j));
    const Eigen::VectorXd theta1 = theta_from_target_cage(cage, pre.refined.singular, target, Eigen::VectorXd());
    Placement pl;
    pl.target = cage.z.mean();
    int frame = 0;
    Eigen::VectorXcd c, f;
    double residual = 0;
    // every frame blends the angles anew, as the pipeline does (4.3.3): all 6 corners change, so the
    // 12 pieces next to them take the product integration of f' ~ r^gamma
    const auto coefficients = [&] {
      // the pipeline asks for the antiderivative fit's residual every frame (a second pass over Q)
      c = conformal_coefficients(pre, (0.05 * (1 + frame++ % 20)) * theta1, pl, &residual);
    };
    const int repeats = want("frame") ? 21 : 201;
    Timing coef = timed(repeats, coefficients);
    std::printf("| conformal per frame: angles -> coefficients | s=%d k=%d | %.2f ms | %.2f ms CPU (median); target: a few ms |\n",
                pre.refined.functions, static_cast<int>(pre.samples.w.size()), 1e3 * coef.wall, 1e3 * coef.cpu);
    if (!want("frame")) return 0;
    // The product's floor: a streaming read of the same matrix on the same threads, measured between
    // the products (interleaved runs, so a load change on the shared machine hits both alike).
    const double gb = 16.0 * pre.coords.size() / 1e9;
    std::vector<double> t_product, t_read, t_frame, cpu_frame;
    volatile double sink = 0;
    for (int r = 0; r < 21; ++r) {
      double a = now();
      f = map_points(pre.coords, c);
      t_product.push_back(now() - a);
      a = now();
      sink = sink + stream_read(pre.coords);
      t_read.push_back(now() - a);
      const Timing one = timed(1, [&] {
        coefficients();
        f = map_points(pre.coords, c);
      });
      t_frame.push_back(one.wall);
      cpu_frame.push_back(one.cpu);
    }
    const double product = median(t_product), read = median(t_read), whole = median(t_frame);
    set_thread_count(1);
    const Timing product1 = timed(11, [&] { f = map_points(pre.coords, c); });
    const Timing read1 = timed(11, [&] { sink = sink + stream_read(pre.coords); });
    set_thread_count(threads);
    std::printf("| conformal precompute with the shape's coordinates | m=%ld s=%d | %.3f s | %d threads |\n", m,
                pre.refined.functions, t_pre, threads);
    std::printf("| conformal per frame: m x s complex product (map_points) | m=%ld s=%d (%.2f GB) | %.2f ms | %d threads, "
                "%.1f GB/s; %.2fx the streaming-read floor of the same matrix (%.2f ms, %.1f GB/s) |\n",
                m, pre.refined.functions, gb, 1e3 * product, threads, gb / product, product / read, 1e3 * read, gb / read);
    std::printf("| conformal per frame: m x s complex product, 1 thread | m=%ld s=%d | %.2f ms | %.2fx the 1-thread "
                "streaming read (%.2f ms); speed-up of %d threads over 1: %.2fx |\n",
                m, pre.refined.functions, 1e3 * product1.wall, product1.wall / read1.wall, 1e3 * read1.wall, threads,
                product1.wall / product);
    std::printf("| conformal per frame: angles -> m mapped points | m=%ld s=%d | %.2f ms | %d threads, %.2f ms CPU; "
                "floor = coefficients + streaming read = %.2f ms (%.2fx it); target under 60 ms; load average %s |\n",
                m, pre.refined.functions, 1e3 * whole, threads, 1e3 * median(cpu_frame), 1e3 * (coef.wall + read),
                whole / (coef.wall + read), load_average().c_str());
  }

  if (want("lshape")) {
    Eigen::VectorXcd z(6);
    z << cd(2, 0), cd(2, 1), cd(1, 1), cd(1, 2), cd(0, 2), cd(0, 0);
    const Cage L = make_cage(z, "L");
    const cd p(0.99, 0.99);
    const double exact = 1.0267919261073;
    Eigen::VectorXcd pv(1);
    pv << p;
    for (auto [pieces, levels] : {std::pair{24, 0}, {96, 0}, {24, 8}, {24, 12}, {48, 12}}) {
      RefineOptions o;
      o.mode = levels ? RefineOptions::Mode::graded : RefineOptions::Mode::uniform;
      o.pieces = pieces;
      o.levels = levels;
      DirichletSolution sol;
      double v = 0;
      const double t = median_time(5, [&] {
        sol = solve_dirichlet(L, Eigen::VectorXi(), o, x_squared);
        v = dirichlet_values(sol, pv)[0];
      });
      std::printf("| L-shape Dirichlet, Cauchy coordinates %s (pieces %d, levels %d) | s=%d | %.4f s | error %.2e at 0.99+0.99i |\n",
                  sol.report.mode.c_str(), pieces, levels, sol.report.s, t, std::abs(v - exact));
    }
    for (double h : {0.05, 0.02, 0.01, 0.005}) {
      PlanarMesh mesh;
      double v = 0;
      const double t = median_time(3, [&] {
        mesh = triangulate_cage(L, h);
        v = fem_value(mesh, x_squared, p);
      });
      std::printf("| baseline: L-shape Dirichlet, P1 FEM (CGAL mesh, Eigen SimplicialLDLT) h=%g | %ld vertices | %.4f s | "
                  "error %.2e at 0.99+0.99i |\n",
                  h, static_cast<long>(mesh.z.size()), t, std::abs(v - exact));
    }
  }
  return 0;
}
