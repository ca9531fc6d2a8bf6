// Conformal-map benchmarks (thesis chapter 4), side by side with a baseline in the same run:
//  precompute: the Hilbert and antiderivative systems for s ~ 200 functions and k ~ 4000 samples,
//              Householder QR (ours) beside the SVD of the same Hilbert matrix (the thesis's method:
//              "up to 15 seconds" with MKL);
//  frame:      per frame from angles to m = 250,000 mapped points (theta -> Hilbert coordinates at the
//              samples -> exp -> antiderivative solve -> one complex mat-vec), beside a streaming read
//              of the coordinate matrix (the memory-bandwidth floor);
//  lshape:     the L-shape Dirichlet problem (DESIGN.md section 8) beside P1 finite elements on CGAL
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
#include "planar/map_points.hpp"
#include "planar/triangulate_cage.hpp"

using namespace deform;
using cd = std::complex<double>;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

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

double stream_read(const Eigen::MatrixXcd& K) {
  const double* p = reinterpret_cast<const double*>(K.data());
  const long count = 2 * K.size();
  std::vector<double> part(thread_count() * 8, 0.0);
  parallel_for(count / 4096 + 1, 1, [&](long b, long e) {
    double s = 0;
    for (long i = b * 4096; i < std::min(count, e * 4096); ++i) s += p[i];
    part[(b * 8) % part.size()] += s;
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

  if (want("frame")) {
    const long m = 250000;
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
    const double t_coef = median_time(21, [&] {
      c = conformal_coefficients(pre, (0.05 * (frame++ % 20)) * theta1, pl);
    });
    const double t_frame = median_time(21, [&] {
      c = conformal_coefficients(pre, (0.05 * (frame++ % 20)) * theta1, pl);
      f = map_points(pre.coords, c);
    });
    volatile double sink = 0;
    const double t_read = median_time(21, [&] { sink = sink + stream_read(pre.coords); });
    std::printf("| conformal precompute with the shape's coordinates | m=%ld s=%d | %.3f s | %d threads |\n", m,
                pre.refined.functions, t_pre, threads);
    std::printf("| conformal per frame: angles -> coefficients | s=%d k=%d | %.4f s | |\n", pre.refined.functions,
                static_cast<int>(pre.samples.w.size()), t_coef);
    std::printf("| conformal per frame: angles -> m mapped points | m=%ld s=%d | %.4f s | %d threads; %.2fx a streaming read "
                "of the coordinates (%.4f s); target under 60 ms |\n",
                m, pre.refined.functions, t_frame, threads, t_frame / t_read, t_read);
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
