#pragma once
// Weighted pose-space deformation weights (Kurihara & Miyata 2004, thesis section 2.3.3) with the
// linear extrapolation term of Sloan et al. 2001. Each mesh element (here: an anchor face) measures
// pose distance with its own joint influences, so an element far from the bones that differ between
// two poses sees them as the same pose.
//
// Poses are #B relative rotation vectors r_k. For element m with joint influences omega_mk the inner
// product is <P, P'>_m = sum_k omega_mk r_k(P) . r_k(P'), the distance d_m(P, P') = |P - P'|_m.
// The rest pose is example 0 (r = 0). The weights a_jm(P), j = 0..D:
//  - linear term: the least-squares (minimum-norm) projection of P onto the span of the example
//    poses in <.,.>_m, beta = G^+ k(P) with G_jl = <P_j, P_l>_m, k_j = <P_j, P>_m; a_j = beta_j for
//    j >= 1 and a_0 = 1 - sum beta. It interpolates the examples when their poses are independent
//    for m and extrapolates linearly beyond them (a 360-degree pose gets weight 2 from a 180-degree
//    example).
//  - RBF term (Gaussian, width = mean distance between the examples for m) fitted to what the linear
//    term leaves at the examples (dependent poses, e.g. several angles of one joint); it sums to 0,
//    so the weights always sum to 1.
#include <Eigen/Core>
#include <vector>

namespace deform {

/// Default uniform share of the joint influences (joint_influences).
constexpr double kWpsdFloor = 0.01;

/// Per-element WPSD data for D examples (the rest pose added as example 0).
struct WpsdModel {
  int examples = 0;             ///< D
  int bones = 0;                ///< #B
  Eigen::MatrixXd omega;        ///< #rows by #B joint influences
  Eigen::MatrixXd poses;        ///< D by 3#B example rotation vectors (bone-major: r_0 x y z, r_1 ...)
  Eigen::MatrixXd gram_pinv;    ///< #rows by D*D: G^+ per element (column-major D by D)
  Eigen::MatrixXd gram_diag;    ///< #rows by D: <P_j, P_j>_m
  Eigen::MatrixXd rbf;          ///< #rows by (D+1)^2: RBF coefficients C (center l, weight j) at l + (D+1) j
  Eigen::VectorXd width;        ///< #rows Gaussian width; 0 = no RBF term for the element
  int rows() const { return static_cast<int>(omega.rows()); }
};

/// Joint influences of the bones' rotations: the rotation of bone k acts at its source joint, between
/// bone k and its parent, so an element feels it with h_k + h_parent(k) (a biceps face on the upper
/// arm feels the elbow); rows normalised to sum 1, then mixed with a uniform `floor` over all bones.
/// The floor lets every element tell distinct example poses apart: without it a face inside a
/// handle whose joints move in no example (the human's hands and feet: h is exactly 1 there) sees
/// every example as the rest pose and cannot reproduce the examples.
///
/// @param H            #rows by #B face fields h_k (face_averages) of the elements
/// @param bone_parent  #B parent bone or -1
/// @param floor        share of the uniform part, in [0, 1) (kWpsdFloor)
/// @return             #rows by #B
Eigen::MatrixXd joint_influences(const Eigen::MatrixXd& H, const Eigen::VectorXi& bone_parent, double floor = kWpsdFloor);

/// Precompute the per-element Gram pseudo-inverses and RBF coefficients.
///
/// @param omega  #rows by #B joint influences (joint_influences)
/// @param poses  D by 3#B example rotation vectors (relative, radians)
/// @return       the model
WpsdModel wpsd_model(const Eigen::MatrixXd& omega, const Eigen::MatrixXd& poses);

/// Weights of every element at a pose.
///
/// @param model  wpsd_model
/// @param pose   #B by 3 relative rotation vectors
/// @return       #rows by D+1 weights (column 0 the rest pose), each row summing to 1
Eigen::MatrixXd wpsd_weights(const WpsdModel& model, const Eigen::MatrixXd& pose);

/// Flatten #B by 3 rotation vectors into one bone-major row (x, y, z per bone).
Eigen::RowVectorXd pose_row(const Eigen::MatrixXd& rotvecs);

}  // namespace deform
