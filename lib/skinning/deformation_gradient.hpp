#pragma once
// Per-face deformation gradients between two poses of one connectivity (thesis section 2.3.3:
// "two triangle edge vectors and the normal disambiguate the transformation", [SP04]).
#include <Eigen/Core>
#include <vector>

namespace deform {

/// T_f with T_f [e1 e2 n] = [e1' e2' n'], e1, e2 two edges of face f and n its unit normal scaled by
/// sqrt(|e1 x e2|) (the [SP04] normal, so a uniform scaling maps to a uniform scaling).
/// Fed to PoissonStitcher::solve these gradients reproduce `deformed` up to translation.
///
/// @param rest      #V by 3 rest positions
/// @param deformed  #V by 3 positions of the same connectivity
/// @param F         #F by 3 faces (non-degenerate in both)
/// @return          #F 3x3 matrices
std::vector<Eigen::Matrix3d> deformation_gradients(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed,
                                                   const Eigen::MatrixXi& F);

}  // namespace deform
