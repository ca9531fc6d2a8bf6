#include "planar/cauchy_green.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace deform {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void refuse_point(long i, cd z, const char* why) {
  std::ostringstream s;
  s.precision(10);
  s << "point " << i << " at (" << z.real() << ", " << z.imag() << ") " << why;
  throw InputError("", s.str());
}

/// One row of the coordinates (order 0) or of derivative `order` (1..3) at point z.
/// `B` is scratch of size n. Writes n values to `row` (contiguous).
void cauchy_green_row(const Eigen::VectorXcd& zc, const Eigen::VectorXcd& A, double tol, int order, long index,
                      cd z, std::vector<cd>& B, cd* row) {
  const long n = zc.size();
  long vertex = -1;
  for (long j = 0; j < n; ++j) {
    B[j] = zc[j] - z;
    if (vertex < 0 && std::abs(B[j]) <= tol) vertex = j;
  }
  for (long j = 0; j < n; ++j) row[j] = 0;
  const cd inv2pii = 1.0 / cd(0, 2 * kPi);
  if (vertex >= 0) {
    if (order > 0) refuse_point(index, z, "lies at a cage vertex, where the derivative coordinates are singular");
  }
  double winding = 0;  // sum of the angles the edges subtend: 2*pi inside, 0 outside
  for (long j = 0; j < n; ++j) {
    const long k = (j + 1) % n;  // edge j runs z_j -> z_k, A[k] = z_k - z_j
    if (j == vertex || k == vertex) continue;  // the singular edges of a vertex, combined below
    const cd r = B[k] / B[j];
    // On the open edge the ratio is a negative real: take the interior-side limit, angle +pi (the
    // interior lies left of a counter-clockwise edge). "On" means within tol of the edge's line. A
    // point rounded just outside keeps its own arg continued past -pi (arg + 2 pi) rather than a
    // snapped pi, so that all edges' angles come from the same B and still sum to 2 pi: snapping
    // alone costs 1e-9 near a vertex, where a 1e-14 offset is a large angle for the other edge.
    // Elsewhere the principal branch: the signed angle the edge subtends, in (-pi, pi).
    const bool on_edge = r.real() < 0 && std::abs((std::conj(B[j]) * A[k]).imag()) <= tol * std::abs(A[k]);
    double angle = std::arg(r);
    if (on_edge && angle < 0) angle += 2 * kPi;
    winding += angle;
    if (order <= 1) {
      const cd L(std::log(std::abs(r)), angle);
      if (order == 0) {  // eq. 3.8, edge j's two terms
        row[j] += B[k] / A[k] * L;
        row[k] -= B[j] / A[k] * L;
      } else {  // Appendix C: C'_j = (-L_{j,j+1}/A_{j+1} + L_{j-1,j}/A_j) / (2 pi i)
        row[j] -= L / A[k];
        row[k] += L / A[k];
      }
    } else {
      const cd p = B[j] * B[k];
      if (order == 2) {  // eq. 3.13: C''_j = (1/(B_{j-1} B_j) - 1/(B_j B_{j+1})) / (2 pi i)
        const cd T = 1.0 / p;
        row[j] -= T;
        row[k] += T;
      } else {  // Appendix E, grouped per edge: (B_j + B_{j+1}) / (B_j B_{j+1})^2
        const cd U = (B[j] + B[k]) / (p * p);
        row[j] -= U;
        row[k] += U;
      }
    }
  }
  if (vertex >= 0) {
    // Limit at z_v (Appendix B): B_v log B_v -> 0 kills the neighbours' singular terms; for C_v the
    // coefficients of the two adjacent logs are both 1 and their ln|B_v| parts cancel.
    const long v = vertex, p = (v + n - 1) % n, q = (v + 1) % n;
    const cd out = zc[q] - zc[v], back = zc[p] - zc[v];
    double interior = std::arg(back / out);  // angle from the outgoing to the incoming edge, CCW
    if (interior <= 0) interior += 2 * kPi;
    row[v] += cd(std::log(std::abs(out) / std::abs(back)), 2 * kPi - interior);
  } else if (winding < kPi) {
    refuse_point(index, z, "lies outside the cage; Cauchy-Green coordinates are defined inside it and on it");
  }
  for (long j = 0; j < n; ++j) row[j] *= inv2pii;
}

Eigen::MatrixXcd evaluate(const Cage& cage, const Eigen::VectorXcd& points, int order) {
  const long n = cage.z.size(), m = points.size();
  Eigen::VectorXcd A(n);  // A[j] = z_j - z_{j-1}, the edge arriving at z_j
  for (long j = 0; j < n; ++j) A[j] = cage.z[j] - cage.z[(j + n - 1) % n];
  const double tol = 1e-12 * cage_scale(cage);
  Eigen::MatrixXcd K(m, n);
  parallel_for(m, 64, [&](long b, long e) {
    std::vector<cd> B(n);
    Eigen::RowVectorXcd row(n);
    for (long i = b; i < e; ++i) {
      cauchy_green_row(cage.z, A, tol, order, i, points[i], B, row.data());
      K.row(i) = row;
    }
  });
  return K;
}

}  // namespace

Eigen::MatrixXcd cauchy_green(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 0); }
Eigen::MatrixXcd cauchy_green_d1(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 1); }
Eigen::MatrixXcd cauchy_green_d2(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 2); }
Eigen::MatrixXcd cauchy_green_d3(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 3); }

}  // namespace deform
