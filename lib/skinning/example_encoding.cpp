#include "skinning/example_encoding.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

#include "core/error.hpp"
#include "skinning/deformation_gradient.hpp"
#include "skinning/rotation_keys.hpp"

namespace deform {

Eigen::Matrix<double, 1, 9> identity_encoding() {
  Eigen::Matrix<double, 1, 9> v;
  v << 0, 0, 0, 1, 1, 1, 0, 0, 0;
  return v;
}

bool polar_decomposition(const Eigen::Matrix3d& T, Eigen::Matrix3d& Q, Eigen::Matrix3d& S) {
  if (!(T.determinant() > 0)) return false;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(T, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Q = svd.matrixU() * svd.matrixV().transpose();
  S = svd.matrixV() * svd.singularValues().asDiagonal() * svd.matrixV().transpose();
  S = 0.5 * (S + S.transpose());
  return true;
}

void check_example_faces(const Eigen::MatrixXd& example, const Eigen::MatrixXi& F, const std::string& source,
                         const std::string& where) {
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = example.row(F(f, 0)), b = example.row(F(f, 1)), c = example.row(F(f, 2));
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    if (!((b - a).cross(c - a).norm() > 1e-12 * scale) || !std::isfinite(scale))
      throw InputError(source, "face " + std::to_string(f) + " is degenerate (zero area) in the example; an example "
                                                           "needs every face of the rest mesh with a nonzero area" + where);
  }
}

EncodedExample encode_example(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& example, const Eigen::MatrixXi& F,
                              const std::vector<Eigen::Matrix3d>& rotations, const std::string& source,
                              const std::string& where) {
  // Degenerate faces first: the gradient of a zero-area face divides by zero.
  check_example_faces(example, F, source, where);
  const std::vector<Eigen::Matrix3d> T = deformation_gradients(rest, example, F);
  EncodedExample e;
  e.values.resize(F.rows(), kEncodedColumns);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::Matrix3d Q, S;
    if (!polar_decomposition(rotations[f].transpose() * T[f], Q, S))
      throw InputError(source, "face " + std::to_string(f) + " is inverted in the example (its deformation gradient "
                                                           "has a non-positive determinant)" + where);
    const Eigen::Vector3d r = rotation_vector_from_quaternion(Eigen::Quaterniond(Q));
    e.values.row(f) << r.x(), r.y(), r.z(), S(0, 0), S(1, 1), S(2, 2), S(0, 1), S(0, 2), S(1, 2);
  }
  return e;
}

}  // namespace deform
