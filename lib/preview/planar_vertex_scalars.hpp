#pragma once
// Per-vertex scalars of a planar frame (`deform preview --colour-by abs-derivative | distortion`):
// the frame mesh is a piecewise-linear map f from the rest triangulation onto the frame, affine on
// each face with Jacobian J (2 x 2). In complex notation (z = x + i y, the planar methods' own
// coordinates, thesis chapter 3) f's Wirtinger derivatives on the face are
//   f_z    = ((J00 + J11) + i (J10 - J01)) / 2,
//   f_zbar = ((J00 - J11) + i (J10 + J01)) / 2,
// so that J's singular values are |f_z| + |f_zbar| and ||f_z| - |f_zbar||, and det J = |f_z|^2 - |f_zbar|^2.
//
// - |f'| := |f_z|. For a holomorphic method's map g (Cauchy-Green, Szegő, conformal: f_zbar = 0 in
//   the limit) it converges to |g'| as the triangulation refines; for a map that is not holomorphic
//   (harmonic, MLS, P2P) it is the similarity part of J: the mean of its two singular values when
//   the face keeps its orientation.
// - conformal distortion := (|f_z| + |f_zbar|) / (|f_z| - |f_zbar|) = sigma_max / sigma_min >= 1
//   (1 = conformal, the face's angles kept). A flipped or collapsed face (|f_zbar| >= |f_z|, det J
//   <= 0) has no finite distortion: it is +infinity, and a vertex with such an incident face gets
//   NaN, which `deform preview` draws grey (the colour bar spans the finite values).
//
// Per vertex, each face's value is averaged over the vertex's incident faces weighted by their rest
// area. A face of zero rest area has no Jacobian and takes no part; a vertex of no face of positive
// rest area gets NaN (grey).
#include <Eigen/Core>

namespace deform {

/// The Wirtinger derivatives of the piecewise-linear map rest -> mapped, per face.
/// @param rest    #V by 2 or more: rest positions (x, y; further columns ignored)
/// @param mapped  #V by 2 or more: the frame's positions of the same vertices
/// @param F       #F by 3 faces over both
/// @param fz      #F: f_z per face (0 for a face of zero rest area)
/// @param fzbar   #F: f_zbar per face (0 likewise)
/// @param area    #F: the face's unsigned rest area (0 = no Jacobian)
/// @throws InternalError for rest and mapped of different sizes or a face index out of range
void planar_face_wirtinger(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F,
                           Eigen::VectorXcd& fz, Eigen::VectorXcd& fzbar, Eigen::VectorXd& area);

/// |f'| = |f_z| per vertex: the rest-area-weighted mean over its incident faces (NaN for a vertex
/// of no face of positive rest area).
/// @param rest, mapped  #V by 2 or more (as planar_face_wirtinger)
/// @param F             #F by 3
/// @return              #V values
Eigen::VectorXd vertex_abs_derivative(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F);

/// The conformal distortion sigma_max / sigma_min per vertex: the rest-area-weighted mean over its
/// incident faces; NaN for a vertex with a flipped or collapsed incident face (of positive rest
/// area) or of no face of positive rest area.
/// @param rest, mapped  #V by 2 or more (as planar_face_wirtinger)
/// @param F             #F by 3
/// @return              #V values, each >= 1 or NaN
Eigen::VectorXd vertex_conformal_distortion(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& mapped, const Eigen::MatrixXi& F);

}  // namespace deform
