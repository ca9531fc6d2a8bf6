#pragma once
// Example shapes in the rotation-invariant form of thesis section 2.3.3: unpose each face with the
// blended rotation R(f) of the example's own pose, take the deformation gradient against the rest
// face and split it by polar decomposition T = Q S; Q is kept as a rotation vector (log space) and
// the symmetric S by its 6 independent entries: 9 scalars per face.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace deform {

/// One encoded example: per face 9 scalars [log Q (3) | S_xx S_yy S_zz S_xy S_xz S_yz].
struct EncodedExample {
  Eigen::MatrixXd values;  ///< #F by 9
};

/// Column layout of EncodedExample::values.
constexpr int kEncodedRotation = 0;  ///< columns 0..2: rotation vector of Q
constexpr int kEncodedSkew = 3;      ///< columns 3..8: S entries (xx, yy, zz, xy, xz, yz)
constexpr int kEncodedColumns = 9;

/// The 9 scalars of the identity (the rest pose, example 0 of eq. 2.4).
Eigen::Matrix<double, 1, 9> identity_encoding();

/// Polar decomposition T = Q S with Q a rotation and S symmetric positive definite, by SVD (stable
/// for nearly singular T, unlike iterative averaging of T and T^-T).
///
/// @param T  3x3 with det(T) > 0
/// @param Q  out: rotation
/// @param S  out: symmetric
/// @return   false if det(T) <= 0 (an inverted or flattened face)
bool polar_decomposition(const Eigen::Matrix3d& T, Eigen::Matrix3d& Q, Eigen::Matrix3d& S);

/// Refuse an example whose faces cannot be encoded: a degenerate (zero-area or non-finite) face, whose
/// deformation gradient would divide by zero. encode_example runs it first; `validate` runs it alone.
///
/// @param example  #V by 3 example positions
/// @param F        #F by 3 faces (the rest connectivity)
/// @param source   the example file, for error messages
/// @param where    appended to a message, e.g. " (job.json: /examples/0/mesh)"; may be empty
/// @throws InputError naming the first such face
void check_example_faces(const Eigen::MatrixXd& example, const Eigen::MatrixXi& F, const std::string& source,
                         const std::string& where = "");

/// Encode one example (section 2.3.3): A_f = R(f)^T T_f, T_f the deformation gradient from the rest
/// face to the example face (two edges and the normal), then A_f = Q_f S_f.
///
/// @param rest       #V by 3 rest positions
/// @param example    #V by 3 example positions (same connectivity)
/// @param F          #F by 3 faces
/// @param rotations  #F blended face rotations R(f) of the example's pose (SkeletalDeformer::face_rotations)
/// @param source     the example file, for error messages
/// @param where      appended to a message (the job's JSON path of the example); may be empty
/// @return           the encoding
/// @throws InputError for a degenerate (zero-area) example face or an inverted one (det T <= 0),
///         naming the face
EncodedExample encode_example(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& example, const Eigen::MatrixXi& F,
                              const std::vector<Eigen::Matrix3d>& rotations, const std::string& source,
                              const std::string& where = "");

/// The matrix A = exp(log Q) S of one row of 9 scalars (eq. 2.4 after blending).
///
/// @param v  9 scalars in the EncodedExample layout
Eigen::Matrix3d decode_transform(const double* v);

}  // namespace deform
