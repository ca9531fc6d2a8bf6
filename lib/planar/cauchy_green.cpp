#include "planar/cauchy_green.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/constants.hpp"
#include "planar/coordinate_rows.hpp"

namespace deform {
namespace {

using cd = std::complex<double>;

/// Per-cage constants: A[j] = z_j - z_{j-1} (the edge arriving at z_j), its inverse and length.
struct EdgeData {
  Eigen::VectorXcd A, invA;
  Eigen::VectorXd lenA;
};

/// Edge j's terms (it runs z_j -> z_k, subtending `angle` at z) of a row of order 0..3.
void add_edge_terms(const EdgeData& ed, int order, long j, long k, double angle, const std::vector<cd>& B,
                    const std::vector<double>& lb, cd* row) {
  if (order <= 1) {
    const cd LA = cd(0.5 * (lb[k] - lb[j]), angle) * ed.invA[k];  // log(B_k/B_j) / A_k
    if (order == 0) {  // eq. 3.8, edge j's two terms
      row[j] += B[k] * LA;
      row[k] -= B[j] * LA;
    } else {  // Appendix C: C'_j = (-L_{j,j+1}/A_{j+1} + L_{j-1,j}/A_j) / (2 pi i)
      row[j] -= LA;
      row[k] += LA;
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

/// One row of the coordinates (order 0) or of derivative `order` (1..3) at point z.
/// `B`, `lb` are scratch of size n. Writes n values to `row` (contiguous).
void cauchy_green_row(const Eigen::VectorXcd& zc, const EdgeData& ed, double tol, int order, long index, cd z,
                      std::vector<cd>& B, std::vector<double>& lb, cd* row) {
  const long n = zc.size();
  long vertex = -1;
  for (long j = 0; j < n; ++j) {
    B[j] = zc[j] - z;
    const double nb = std::norm(B[j]);
    if (vertex < 0 && nb <= tol * tol) vertex = j;
    // ln|B_j|^2 once per vertex: each edge's ln|B_{j+1}/B_j| is a difference of two of them
    if (order <= 1) lb[j] = std::log(nb);
  }
  for (long j = 0; j < n; ++j) row[j] = 0;
  if (vertex >= 0 && order > 0)
    refuse_cage_point(index, z, "lies at a cage vertex, where the derivative coordinates are singular");
  double winding = 0;  // sum of the angles the edges subtend: 2*pi inside, 0 outside
  for (long j = 0; j < n; ++j) {
    const long k = (j + 1) % n;  // edge j runs z_j -> z_k; A[k] = z_k - z_j
    if (j == vertex || k == vertex) continue;  // the singular edges of a vertex, combined below
    // arg(B_k / B_j) = arg(conj(B_j) B_k): no complex division.
    // On the open edge the ratio is a negative real: take the interior-side limit, angle +pi (the
    // interior lies left of a counter-clockwise edge). "On" means within tol of the edge's line. A
    // point rounded just outside keeps its own arg continued past -pi (arg + 2 pi) rather than a
    // snapped pi, so that all edges' angles come from the same B and still sum to 2 pi: snapping
    // alone costs 1e-9 near a vertex, where a 1e-14 offset is a large angle for the other edge.
    // Elsewhere the principal branch: the signed angle the edge subtends, in (-pi, pi).
    const cd P = std::conj(B[j]) * B[k];
    double angle = std::atan2(P.imag(), P.real());
    if (angle < 0 && P.real() < 0 && std::abs((std::conj(B[j]) * ed.A[k]).imag()) <= tol * ed.lenA[k])
      angle += 2 * kPi;
    winding += angle;
    add_edge_terms(ed, order, j, k, angle, B, lb, row);
  }
  if (vertex >= 0) {
    // Limit at z_v (Appendix B): B_v log B_v -> 0 kills the neighbours' singular terms; for C_v the
    // coefficients of the two adjacent logs are both 1 and their ln|B_v| parts cancel, leaving
    // ln(|A_{v+1}|/|A_v|) + i (2 pi - interior angle): the angle the two edges subtend from inside.
    // (Appendix B's "angle z_{j-1} z_j z_{j+1}" is this one, measured on the outer side.)
    const long v = vertex, p = (v + n - 1) % n, q = (v + 1) % n;
    const cd out = zc[q] - zc[v], back = zc[p] - zc[v];
    double interior = std::arg(back / out);  // angle from the outgoing to the incoming edge, CCW
    if (interior <= 0) interior += 2 * kPi;
    row[v] += cd(std::log(std::abs(out) / std::abs(back)), 2 * kPi - interior);
  } else if (winding < kPi) {
    refuse_cage_point(index, z, "lies outside the cage; Cauchy-Green coordinates are defined inside it and on it");
  }
  const cd inv2pii = 1.0 / cd(0, 2 * kPi);
  for (long j = 0; j < n; ++j) row[j] *= inv2pii;
}

Eigen::MatrixXcd evaluate(const Cage& cage, const Eigen::VectorXcd& points, int order) {
  const long n = cage.z.size(), m = points.size();
  EdgeData ed;
  ed.A.resize(n);
  for (long j = 0; j < n; ++j) ed.A[j] = cage.z[j] - cage.z[(j + n - 1) % n];
  ed.invA = ed.A.cwiseInverse();
  ed.lenA = ed.A.cwiseAbs();
  const double tol = 1e-12 * cage_scale(cage);
  return coordinate_rows(m, n, n, 4, [&](long i, std::vector<cd>& B, std::vector<double>& lb, cd* row) {
    cauchy_green_row(cage.z, ed, tol, order, i, points[i], B, lb, row);
  });
}

}  // namespace

Eigen::MatrixXcd cauchy_green(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 0); }
Eigen::MatrixXcd cauchy_green_d1(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 1); }
Eigen::MatrixXcd cauchy_green_d2(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 2); }
Eigen::MatrixXcd cauchy_green_d3(const Cage& cage, const Eigen::VectorXcd& points) { return evaluate(cage, points, 3); }

}  // namespace deform
