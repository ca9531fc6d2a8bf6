#pragma once
// Example shapes in the rotation-invariant form of thesis section 2.3.3: unpose each face with the
// blended rotation R(f) of the example's own pose, take the deformation gradient against the rest
// face and split it by polar decomposition T = Q S; Q is kept as a rotation vector (log space) and
// the symmetric S by its 6 independent entries: 9 scalars per face.
#include <Eigen/Core>
#include <cmath>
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

/// Rodrigues' formula with the unnormalised axis v, exp([v]x) = I + a [v]x + b (v v^T - t^2 I), at
/// t^2 = |v|^2: a = sin(t)/t and b = (1 - cos(t))/t^2. Most blended faces turn by well under 0.5 rad
/// (the human's fields: RMS 0.085 rad); there a and b are even series in t^2, truncated where the
/// next term is below 1e-19 (t^16/17!) and evaluated pairwise (Estrin's scheme, a short dependency
/// chain), so no square root, division or sine is needed; valid for t^2 < kRodriguesSeriesLimit.
/// A template over the scalar: `double`, or a GCC vector of doubles (the context blend kernel runs
/// it on several faces at once, lane by lane the same operations, so the same bits).
template <typename T>
EIGEN_ALWAYS_INLINE void rodrigues_series(T t2, T& a, T& b) {
  const T x2 = t2 * t2, x4 = x2 * x2;
  // Constants as products: a division by a literal is not turned into a multiplication.
  a = (1.0 - t2 * (1.0 / 6)) + x2 * ((1.0 / 120) - t2 * (1.0 / 5040)) +
      x4 * (((1.0 / 362880) - t2 * (1.0 / 39916800)) + x2 * ((1.0 / 6227020800) - t2 * (1.0 / 1307674368000)));
  b = (0.5 - t2 * (1.0 / 24)) + x2 * ((1.0 / 720) - t2 * (1.0 / 40320)) +
      x4 * (((1.0 / 3628800) - t2 * (1.0 / 479001600)) + x2 * ((1.0 / 87178291200) - t2 * (1.0 / 20922789888000)));
}

/// t^2 below which rodrigues_series is used (t = 0.5 rad).
constexpr double kRodriguesSeriesLimit = 0.25;

/// a and b of Rodrigues' formula for any t^2: rodrigues_series below kRodriguesSeriesLimit, else
/// the closed form.
EIGEN_ALWAYS_INLINE void rodrigues_coefficients(double t2, double& a, double& b) {
  if (t2 < kRodriguesSeriesLimit) {
    rodrigues_series(t2, a, b);
  } else {
    const double t = std::sqrt(t2);
    a = std::sin(t) / t;
    b = (1 - std::cos(t)) / t2;
  }
}

/// R A with A = exp(log Q) S decoded from one row of 9 scalars (eq. 2.4 after blending), composed
/// with a rotation R (the skeletal R(f) of the face). Forced inline and written out in scalars: the
/// context method runs it for every face in every frame, and at -O2 Eigen's 3x3 products were not
/// inlined there and loops went through memory.
///
/// @param R  3x3 (identity for A alone)
/// @param v  9 scalars in the EncodedExample layout
EIGEN_ALWAYS_INLINE Eigen::Matrix3d rotation_times_decoded(const Eigen::Matrix3d& R, const double* v) {
  const double x = v[0], y = v[1], z = v[2];
  const double t2 = x * x + y * y + z * z;
  double a, b;
  rodrigues_coefficients(t2, a, b);
  const double Q[3][3] = {{1 + b * (x * x - t2), b * x * y - a * z, b * x * z + a * y},
                          {b * x * y + a * z, 1 + b * (y * y - t2), b * y * z - a * x},
                          {b * x * z - a * y, b * y * z + a * x, 1 + b * (z * z - t2)}};
  const auto row_times = [](const double* r, const double (&B)[3][3], double* out) {
    out[0] = r[0] * B[0][0] + r[1] * B[1][0] + r[2] * B[2][0];
    out[1] = r[0] * B[0][1] + r[1] * B[1][1] + r[2] * B[2][1];
    out[2] = r[0] * B[0][2] + r[1] * B[1][2] + r[2] * B[2][2];
  };
  // S symmetric: xx yy zz xy xz yz at v[3..8].
  const double S[3][3] = {{v[3], v[6], v[7]}, {v[6], v[4], v[8]}, {v[7], v[8], v[5]}};
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    const double Rr[3] = {R(r, 0), R(r, 1), R(r, 2)};
    double RQr[3], Mr[3];
    row_times(Rr, Q, RQr);
    row_times(RQr, S, Mr);
    M(r, 0) = Mr[0], M(r, 1) = Mr[1], M(r, 2) = Mr[2];
  }
  return M;
}

/// The matrix A = exp(log Q) S of one row of 9 scalars (eq. 2.4 after blending).
///
/// @param v  9 scalars in the EncodedExample layout
inline Eigen::Matrix3d decode_transform(const double* v) { return rotation_times_decoded(Eigen::Matrix3d::Identity(), v); }

}  // namespace deform
