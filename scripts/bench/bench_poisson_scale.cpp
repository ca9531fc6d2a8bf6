// Scale curve of the skeletal precompute's Poisson system (thesis eq. 2.3, issue 10): CGAL's
// armadillo (libcgal-demo) subdivided from 26k to ~2M vertices; per size the cotangent Laplacian's
// assembly, the reduction to the free vertices, the factorization with Eigen's SimplicialLDLT (AMD,
// what PoissonStitcher uses) and with CHOLMOD's supernodal LLT (Eigen's CholmodSupport), one solve of
// 3 right-hand sides with each, and the peak memory of each.
//
// Every measurement runs in a child process of its own (fork), so its peak resident memory
// (ru_maxrss from wait4) is that of the mesh, the Laplacian and that backend's factor alone.
// Medians of 3 runs up to 416k vertices, 1 run above (--repeat sets the small-size count).
// Correctness beside the timings: each backend's solution of L_ff x = L_ff x_true (x_true the vertex
// positions) against x_true, and the two backends' solutions against each other.
//
// Usage: bench_poisson_scale [--max-vertices N] [--repeat N]
//        [--backend ldlt|cholmod|stitcher-cholmod|stitcher-ldlt] [--backends all|stitcher|fields]
// CHOLMOD's speed is its BLAS's: Debian's default is the reference BLAS (libblas3, one thread). To
// measure it with OpenBLAS without switching the system's BLAS, run with LD_LIBRARY_PATH pointing
// at an OpenBLAS libblas.so.3 (docs/PERFORMANCE.md gives the command).
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <unordered_map>
#include <vector>

#include "armadillo_rig.hpp"
#include "mesh/cotangent_laplacian.hpp"
#include "mesh/mesh_io.hpp"
#include "skinning/influence_fields.hpp"
#include "skinning/poisson_stitch.hpp"

using namespace deform;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Loop-free midpoint subdivision: every triangle into 4, one new vertex per edge (x4 vertices).
TriMesh midpoint_subdivide(const TriMesh& m) {
  std::unordered_map<uint64_t, int> mid;
  mid.reserve(static_cast<size_t>(m.F.rows()) * 2);
  std::vector<Eigen::RowVector3d> extra;
  const int nv = static_cast<int>(m.V.rows());
  auto midpoint = [&](int a, int b) {
    const uint64_t key = (uint64_t(std::min(a, b)) << 32) | uint64_t(std::max(a, b));
    auto [it, fresh] = mid.emplace(key, nv + static_cast<int>(extra.size()));
    if (fresh) extra.push_back(0.5 * (m.V.row(a) + m.V.row(b)));
    return it->second;
  };
  TriMesh out;
  out.F.resize(4 * m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(nv + static_cast<Eigen::Index>(extra.size()), 3);
  out.V.topRows(nv) = m.V;
  for (size_t i = 0; i < extra.size(); ++i) out.V.row(nv + static_cast<Eigen::Index>(i)) = extra[i];
  return out;
}

/// Split faces (every k-th, evenly spread) at their centroid until the mesh has `target` vertices:
/// a conforming refinement between two midpoint levels (no T-junctions).
TriMesh centroid_split_to(const TriMesh& m, long target) {
  const long add = std::min<long>(target - m.V.rows(), m.F.rows());
  if (add <= 0) return m;
  const double step = double(m.F.rows()) / double(add);
  TriMesh out;
  out.V.resize(m.V.rows() + add, 3);
  out.V.topRows(m.V.rows()) = m.V;
  out.F.resize(m.F.rows() + 2 * add, 3);
  Eigen::Index nf = 0, nv = m.V.rows();
  long next = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    if (next < add && f == static_cast<Eigen::Index>(next * step)) {
      const int o = static_cast<int>(nv++);
      out.V.row(o) = (m.V.row(a) + m.V.row(b) + m.V.row(c)) / 3.0;
      out.F.row(nf++) << a, b, o;
      out.F.row(nf++) << b, c, o;
      out.F.row(nf++) << c, a, o;
      ++next;
    } else {
      out.F.row(nf++) << a, b, c;
    }
  }
  out.F.conservativeResize(nf, 3);
  out.V.conservativeResize(nv, 3);
  return out;
}

/// Access to the CHOLMOD factor behind Eigen's wrapper (to count its entries).
struct CholmodLLT : Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
  double factor_entries() {
    cholmod_factor* L = this->m_cholmodFactor;
    return L && L->is_super ? double(L->xsize) : 0;
  }
};

struct Result {
  double laplacian_s = 0, reduce_s = 0, factor_s = 0, solve_s = 0, factor_nnz = 0, error = 0;
  long vertices = 0;
  int ok = 0;
};

const char* backend_name(int backend) {
  static const char* names[] = {"Eigen SimplicialLDLT", "CHOLMOD supernodal LLT", "PoissonStitcher, CHOLMOD",
                                "PoissonStitcher, SimplicialLDLT", "influence fields, CHOLMOD",
                                "influence fields, SimplicialLDLT"};
  return names[backend];
}

/// One measurement in this (child) process. backend 0: SimplicialLDLT, 1: CHOLMOD supernodal (the
/// factorizations alone); 2, 3: the whole PoissonStitcher construction with that backend forced
/// (reduction, factorization, the factor read out into the stitcher's plain L D L^T arrays, corner
/// gradients), translation pins at vertex 0 as above. Its error: a solve with identity gradients,
/// which reproduces the rest mesh exactly (eq. 2.3 with S = I: L x = L V), against the rest mesh.
Result measure(const TriMesh& mesh, int backend, Eigen::MatrixXd* x_out) {
  Result r;
  r.vertices = mesh.V.rows();
  auto t = std::chrono::steady_clock::now();
  const Eigen::SparseMatrix<double> L = cotangent_laplacian(mesh);
  r.laplacian_s = seconds_since(t);
  if (backend >= 4) {
    // The harmonic fields of three bones (eq. 2.1) with that backend forced: handles are the 2% of
    // vertices lowest in x, highest in x and highest in y. Factor + 3 solves; error: the fields'
    // partition of unity (they sum to 1 exactly in exact arithmetic).
    const long nv = mesh.V.rows(), k = std::max<long>(1, nv / 50);
    Eigen::VectorXi handles = Eigen::VectorXi::Constant(nv, -1);
    std::vector<int> order(nv);
    for (int axis = 0; axis < 3; ++axis) {
      for (long v = 0; v < nv; ++v) order[v] = static_cast<int>(v);
      const int c = axis == 2 ? 1 : 0;
      const double sign = axis == 0 ? 1 : -1;
      std::nth_element(order.begin(), order.begin() + k, order.end(),
                       [&](int a, int b) { return sign * mesh.V(a, c) < sign * mesh.V(b, c); });
      for (long i = 0; i < k; ++i)
        if (handles(order[i]) < 0) handles(order[i]) = axis;
    }
    t = std::chrono::steady_clock::now();
    const InfluenceFields f = influence_fields(mesh, L, handles, 3, "",
                                               backend == 4 ? PoissonBackend::kCholmodSupernodal : PoissonBackend::kSimplicialLdlt);
    r.factor_s = seconds_since(t);
    r.error = (f.W.rowwise().sum().array() - 1).abs().maxCoeff();
    r.ok = 1;
    return r;
  }
  if (backend >= 2) {
    t = std::chrono::steady_clock::now();
    const PoissonStitcher st(mesh, L, {0}, PinMode::kTranslation, "",
                             backend == 2 ? PoissonBackend::kCholmodSupernodal : PoissonBackend::kSimplicialLdlt);
    r.factor_s = seconds_since(t);
    r.factor_nnz = double(st.factor_nonzeros() + st.factor().dinv.size);
    const std::vector<Eigen::Matrix3d> identity(mesh.F.rows(), Eigen::Matrix3d::Identity());
    t = std::chrono::steady_clock::now();
    const Eigen::MatrixXd X = st.solve(identity, mesh.V.topRows(1));
    r.solve_s = seconds_since(t);
    r.error = (X - mesh.V).norm() / mesh.V.norm();
    r.ok = 1;
    return r;
  }
  // The stitcher's reduced system in translation mode: one fixed vertex (0), the rest free.
  t = std::chrono::steady_clock::now();
  const long n = mesh.V.rows() - 1;
  const Eigen::SparseMatrix<double> A = L.bottomRightCorner(n, n);
  r.reduce_s = seconds_since(t);
  const Eigen::MatrixXd x_true = mesh.V.bottomRows(n);
  const Eigen::MatrixXd b = A * x_true;
  Eigen::MatrixXd x;
  if (backend == 0) {
    t = std::chrono::steady_clock::now();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    r.factor_s = seconds_since(t);
    if (ldlt.info() != Eigen::Success) return r;
    r.factor_nnz = double(ldlt.matrixL().nestedExpression().nonZeros());
    t = std::chrono::steady_clock::now();
    x = ldlt.solve(b);
    r.solve_s = seconds_since(t);
  } else {
    CholmodLLT llt;
    t = std::chrono::steady_clock::now();
    llt.compute(A);
    r.factor_s = seconds_since(t);
    if (llt.info() != Eigen::Success) return r;
    r.factor_nnz = llt.factor_entries();
    t = std::chrono::steady_clock::now();
    x = llt.solve(b);
    r.solve_s = seconds_since(t);
  }
  r.error = (x - x_true).norm() / x_true.norm();
  r.ok = 1;
  if (x_out) *x_out = x;
  return r;
}

/// measure() in a forked child; peak memory in MB from wait4.
Result measure_in_child(const TriMesh& mesh, int backend, double* peak_mb) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Result r = measure(mesh, backend, nullptr);
    if (write(fd[1], &r, sizeof r) != sizeof r) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Result r;
  if (read(fd[0], &r, sizeof r) != sizeof r) r = Result{};
  close(fd[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  *peak_mb = double(ru.ru_maxrss) / 1024.0;
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  long max_vertices = 2100000;
  int repeat = 3;
  int first_backend = 0, last_backend = 1;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--max-vertices")) max_vertices = std::atol(argv[i + 1]);
    if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--backend")) {
      const std::string b = argv[i + 1];
      first_backend = last_backend = b == "ldlt" ? 0 : b == "cholmod" ? 1 : b == "stitcher-cholmod" ? 2 : 3;
    }
    // --backends all: the four side by side; --backends stitcher: the stitcher with each backend
    if (!std::strcmp(argv[i], "--backends") && !std::strcmp(argv[i + 1], "all")) first_backend = 0, last_backend = 3;
    if (!std::strcmp(argv[i], "--backends") && !std::strcmp(argv[i + 1], "stitcher")) first_backend = 2, last_backend = 3;
    // --backends fields: the influence fields (3 bones) with each backend, factor + solves
    if (!std::strcmp(argv[i], "--backends") && !std::strcmp(argv[i + 1], "fields")) first_backend = 4, last_backend = 5;
  }
  const std::string file = bench::extract_armadillo();
  if (file.empty()) {
    std::fprintf(stderr, "bench_poisson_scale: libcgal-demo's armadillo is missing (apt-get install libcgal-demo)\n");
    return 1;
  }
  // Sizes: the armadillo, three midpoint levels, and ~2M vertices by centroid splits of level 3.
  std::vector<TriMesh> meshes;
  meshes.push_back(read_mesh(file));
  for (int l = 0; l < 3; ++l) meshes.push_back(midpoint_subdivide(meshes.back()));
  meshes.push_back(centroid_split_to(meshes.back(), 2000000));
  // The peak memory of a child includes the parent's pages it inherited: the meshes. Report it.
  rusage self{};
  getrusage(RUSAGE_SELF, &self);
  std::printf("parent (all meshes built) peak RSS: %.0f MB\n\n", double(self.ru_maxrss) / 1024.0);

  std::printf("| vertices | Laplacian assembly | reduce | backend | factor (ordering + numeric) | factor entries | one solve (3 rhs) | peak RSS | rel. error | runs |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const TriMesh& m : meshes) {
    if (m.V.rows() > max_vertices) break;
    const int runs = m.V.rows() <= 500000 ? repeat : 1;
    for (int backend = first_backend; backend <= last_backend; ++backend) {
      std::vector<double> lap, red, fac, sol, mem;
      Result last;
      for (int k = 0; k < runs; ++k) {
        double peak = 0;
        last = measure_in_child(m, backend, &peak);
        if (!last.ok) break;
        lap.push_back(last.laplacian_s);
        red.push_back(last.reduce_s);
        fac.push_back(last.factor_s);
        sol.push_back(last.solve_s);
        mem.push_back(peak);
      }
      if (lap.empty()) {
        std::printf("| %ld | - | - | %s | failed | - | - | - | - | - |\n", long(m.V.rows()),
                    backend_name(backend));
        continue;
      }
      std::printf("| %ld | %.3f s | %.3f s | %s | **%.3f s** | %.1f M | %.3f s | %.0f MB | %.1e | %d |\n", long(m.V.rows()),
                  median(lap), median(red), backend_name(backend), median(fac),
                  last.factor_nnz / 1e6, median(sol), median(mem), last.error, runs);
      std::fflush(stdout);
    }
  }
  std::printf("\n");
  // Agreement of the two backends on the smallest mesh, last: CHOLMOD starts OpenMP threads, and
  // libgomp's pool does not survive a fork (a child measured after it would hang).
  {
    Eigen::MatrixXd xs, xc;
    measure(meshes[0], 0, &xs);
    measure(meshes[0], 1, &xc);
    std::printf("backends agree on %ld vertices: |x_ldlt - x_cholmod| / |x| = %.2e\n", long(meshes[0].V.rows()),
                (xs - xc).norm() / xs.norm());
  }
  return 0;
}
