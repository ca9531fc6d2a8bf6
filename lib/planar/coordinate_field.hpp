#pragma once
// One coordinate function sampled over a raster grid, for visualization (thesis Figures 3.5, 3.7,
// 3.9, 3.11: real, imaginary and absolute parts of one coordinate). The raster module writes the EXR.
#include <Eigen/Core>
#include <complex>

#include "planar/cage.hpp"

namespace deform {

/// Values of one coordinate function on a width x height grid, row-major (index y * width + x).
struct CoordinateField {
  int width = 0, height = 0;
  Eigen::VectorXcd value;                  ///< k_j at the grid point; 0 where invalid
  Eigen::Array<bool, Eigen::Dynamic, 1> valid;  ///< the point lies inside the cage or on it
};

/// Evaluate coordinate function j at grid point (x, y) = origin + spacing * (x, y).
///
/// The function is column j of K * combine, with K the Cauchy-Green coordinates (eq. 3.8): pass an
/// empty `combine` for Cauchy-Green itself, the Szegő matrix M (n by n) for G_j, or the P2P matrix N
/// (n by p) for P_j. Computed in blocks of points, never as a full grid-by-n matrix.
///
/// @param cage     n vertices
/// @param combine  empty, or n by s
/// @param j        function index, 0 <= j < (combine empty ? n : s)
/// @throws InternalError for j out of range or a bad combine shape (callers check --function)
CoordinateField coordinate_field(const Cage& cage, const Eigen::MatrixXcd& combine, int j,
                                 std::complex<double> origin, double spacing, int width, int height);

}  // namespace deform
