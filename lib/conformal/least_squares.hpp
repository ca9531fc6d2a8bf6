#pragma once
// The two boundary least-squares systems of chapter 4, prefactored once by Householder QR (never the
// normal equations, which square the condition number; docs/DESIGN.md section 2):
//  - the Dirichlet / Hilbert system (eq. 4.6): real, k x 2s, unknowns (Re f_c, Im f_c) interleaved;
//    co-rank one (an imaginary constant has zero real part), fixed by one extra row sum_c Im f_c = 0;
//  - the antiderivative system (eq. 4.7): complex, k x s; co-rank one (a constant has zero
//    derivative), fixed by one extra row sum_c d_c = 0.
// Rows are weighted by the square root of the samples' arc length, so the fit minimises (4.5).
// The factors are plain matrices, so a caller may cache them.
#include <Eigen/Core>

namespace deform {

struct HilbertSystem {
  Eigen::MatrixXd qr;        ///< (k+1) x 2s Householder QR factors (Eigen's HouseholderQR layout)
  Eigen::VectorXd hcoeffs;   ///< 2s Householder coefficients
  Eigen::VectorXd sqrt_weight;  ///< k
};

/// A prefactored complex least-squares system A = Q R, solved once per frame. Q's s columns are
/// held explicitly (not as Householder reflectors): a frame's solve is then Q^H b, one mat-vec split
/// over both cores, and the residual b - Q Q^H b a second one, instead of s reflectors applied one
/// after another (serial; docs/PERFORMANCE_HISTORY.md, "Per frame, angles -> 250,000 mapped
/// points").
struct AntiderivativeSystem {
  Eigen::MatrixXcd q;           ///< rows x s orthonormal columns (rows = k + 1 with a gauge row, else k)
  Eigen::MatrixXcd r;           ///< s x s upper triangular
  Eigen::VectorXd sqrt_weight;  ///< k
};

/// Factor the Dirichlet system of eq. 4.6.
///
/// @param C       k by s generalized Cauchy coordinates at the boundary samples
/// @param weight  k arc-length weights
HilbertSystem factor_hilbert(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight);

/// Coefficients f (s complex) whose Cauchy transform g = C f has Re g closest to u on the boundary
/// (the discrete Hilbert transform, 4.5.2), one column per data column.
///
/// @param u  k by q real boundary data at the samples
/// @return   s by q complex coefficients, gauge sum_c Im f_c = 0
Eigen::MatrixXcd hilbert_solve(const HilbertSystem& h, const Eigen::MatrixXd& u);

/// Factor the antiderivative system of eq. 4.7.
///
/// @param D       k by s derivative coordinates at the boundary samples
/// @param weight  k arc-length weights
AntiderivativeSystem factor_antiderivative(const Eigen::MatrixXcd& D, const Eigen::VectorXd& weight);

/// Factor the boundary fit of a holomorphic function's values: C d closest to f at the samples
/// (complex, k x s, full column rank, no gauge row). Used for the antiderivative by integration
/// along the boundary (conformal_map.hpp), the more accurate alternative to eq. 4.7.
///
/// @param C       k by s generalized Cauchy coordinates at the samples
/// @param weight  k arc-length weights
AntiderivativeSystem factor_boundary_fit(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight);

/// Coefficients d (s complex) with A d closest to the data at the samples, A the matrix the system
/// was factored from (D for eq. 4.7 with the gauge sum_c d_c = 0; C for factor_boundary_fit).
///
/// @param fprime    k values at the samples (f' for 4.7, f for the boundary fit)
/// @param residual  if given: the arc-length RMS of A d - data relative to that of the data
Eigen::VectorXcd antiderivative_solve(const AntiderivativeSystem& a, const Eigen::VectorXcd& fprime,
                                      double* residual = nullptr);

/// Largest |Re(C f) - u| over the boundary samples, relative to the range of u (1 if u is constant):
/// the residual of the Dirichlet fit that refinement is chosen by. By the maximum principle the
/// error of the harmonic extension anywhere inside is at most the boundary's largest error, so this
/// bounds the interior error (sampled: between samples near a corner it may be larger). Measured on
/// the L-shape (x^2 data, range 4): residual 3.7e-6 with an error of 2.2e-8 at 0.99+0.99i.
///
/// @param C       k by s coordinates at the samples
/// @param weight  k arc-length weights
/// @param f       s by q coefficients
/// @param u       k by q data
/// @return        the largest relative residual over the q columns
double boundary_residual(const Eigen::MatrixXcd& C, const Eigen::VectorXd& weight, const Eigen::MatrixXcd& f,
                         const Eigen::MatrixXd& u);

}  // namespace deform
