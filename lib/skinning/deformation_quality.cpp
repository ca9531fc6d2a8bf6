#include "skinning/deformation_quality.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace deform {

double signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double vol = 0;
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    vol += a.dot(b.cross(c));
  }
  return vol / 6.0;
}

double min_edge_length_ratio(const Eigen::MatrixXd& rest, const Eigen::MatrixXd& deformed, const Eigen::MatrixXi& F) {
  double r = std::numeric_limits<double>::infinity();
  for (long f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int i = F(f, c), j = F(f, (c + 1) % 3);
      const double l0 = (rest.row(i) - rest.row(j)).norm();
      if (l0 > 0) r = std::min(r, (deformed.row(i) - deformed.row(j)).norm() / l0);
    }
  return r;
}

}  // namespace deform

namespace deform {

double centred_signed_volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  if (V.rows() == 0) return 0;
  const Eigen::RowVector3d c = V.colwise().mean();
  double vol = 0;
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = (V.row(F(f, 0)) - c).transpose(), b = (V.row(F(f, 1)) - c).transpose(),
                          d = (V.row(F(f, 2)) - c).transpose();
    vol += a.dot(b.cross(d));
  }
  return vol / 6.0;
}

std::vector<char> faces_agree_with_neighbourhood(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  // Twice-area normals, summed at the vertices; a face's neighbourhood is its corners' sums minus
  // its own three contributions. Plain 3-vectors (one cache line per face), not strided Eigen rows.
  std::vector<Eigen::Vector3d> N(static_cast<size_t>(F.rows()));
  std::vector<Eigen::Vector3d> at_vertex(static_cast<size_t>(V.rows()), Eigen::Vector3d::Zero());
  const long nv = V.rows();
  const double* x = V.data();
  const auto point = [&](int v) { return Eigen::Vector3d(x[v], x[v + nv], x[v + 2 * nv]); };
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = point(F(f, 0));
    N[static_cast<size_t>(f)] = (point(F(f, 1)) - a).cross(point(F(f, 2)) - a);
    for (int k = 0; k < 3; ++k) at_vertex[static_cast<size_t>(F(f, k))] += N[static_cast<size_t>(f)];
  }
  std::vector<char> agree(static_cast<size_t>(F.rows()), 1);
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d& n = N[static_cast<size_t>(f)];
    const Eigen::Vector3d around = at_vertex[static_cast<size_t>(F(f, 0))] + at_vertex[static_cast<size_t>(F(f, 1))] +
                                   at_vertex[static_cast<size_t>(F(f, 2))] - 3 * n;
    agree[static_cast<size_t>(f)] = n.dot(around) >= 0;
  }
  return agree;
}

QualityReference::QualityReference(const Eigen::MatrixXd& rest, const Eigen::MatrixXi& F)
    : F_(F), rest_volume_(centred_signed_volume(rest, F)), rest_inverse_length_(3 * F.rows()),
      rest_agrees_(faces_agree_with_neighbourhood(rest, F)) {
  for (long f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const double l0 = (rest.row(F(f, c)) - rest.row(F(f, (c + 1) % 3))).norm();
      rest_inverse_length_(3 * f + c) = l0 > 0 ? 1.0 / l0 : 0.0;
    }
}

DeformationQuality QualityReference::measure(const Eigen::MatrixXd& deformed) const {
  DeformationQuality q;
  q.volume_ratio = rest_volume_ != 0 ? centred_signed_volume(deformed, F_) / rest_volume_ : 0;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (long f = 0; f < F_.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const double inv = rest_inverse_length_(3 * f + c);
      if (inv == 0) continue;
      const long nv = deformed.rows();
      const double* x = deformed.data();
      const int i = F_(f, c), j = F_(f, (c + 1) % 3);
      const double dx = x[i] - x[j], dy = x[i + nv] - x[j + nv], dz = x[i + 2 * nv] - x[j + 2 * nv];
      const double r = std::sqrt(dx * dx + dy * dy + dz * dz) * inv;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
    }
  if (!(lo <= hi)) lo = hi = 1;  // no edge of positive rest length
  q.min_edge_ratio = lo;
  q.max_edge_ratio = hi;
  const std::vector<char> agree = faces_agree_with_neighbourhood(deformed, F_);
  for (size_t f = 0; f < agree.size(); ++f) q.inverted_faces += rest_agrees_[f] && !agree[f];
  return q;
}

}  // namespace deform
