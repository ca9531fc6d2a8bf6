#include "planar_job/planar_conformal_derivative.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "conformal/boundary_quadrature.hpp"
#include "conformal/generalized_cauchy.hpp"
#include "core/constants.hpp"
#include "core/row_blocked_product.hpp"
#include "planar/derivative_sample.hpp"

namespace deform {

Eigen::VectorXcd conformal_frame_derivative(const RefinedCage& refined, const Eigen::VectorXcd& c,
                                            const Eigen::VectorXcd& points) {
  return row_blocked_product(generalized_cauchy_d1(refined, points), Eigen::MatrixXcd(c)).col(0);
}

void put_conformal_derivative_samples(const Cage& cage, const RefinedCage& refined, const Eigen::VectorXcd& points,
                                      Blob& cached) {
  // |f'| over the shape (off the cage vertices, where f' may vanish or blow up at a corner whose
  // angle changes), at most kDerivativeSamples points spread evenly.
  cached.put("D1", generalized_cauchy_d1(refined, derivative_sample_points(cage, points)));
  // Edge directions: f' at 4 samples per piece (not the fit's own), theta prescribed there, and the
  // original edge each sample lies on; only samples in the middle 90% of their edge. Within the end
  // 5%, at a corner the map flattens, f' vanishes like a power of the distance and its direction is
  // that of the discretisation's error, not of theta (bar to triangle: f' ~ r^1.43 at the bar's
  // top-left corner); tests/conformal/test_bar_triangle.cpp checks the positions there.
  const BoundaryQuadrature all = sample_pieces(refined, 4);
  std::vector<Eigen::Index> keep;
  const long n = cage.z.size();
  for (Eigen::Index i = 0; i < all.w.size(); ++i) {
    const int e = refined.edge[all.piece[i]];
    const double t = std::real((all.w[i] - cage.z[e]) / (cage.z[(e + 1) % n] - cage.z[e]));
    if (t >= 0.05 && t <= 0.95) keep.push_back(i);
  }
  BoundaryQuadrature q;
  q.w.resize(keep.size());
  q.weight.resize(keep.size());
  q.piece.resize(keep.size());
  q.t.resize(keep.size());
  for (size_t i = 0; i < keep.size(); ++i) {
    q.w[i] = all.w[keep[i]];
    q.weight[i] = all.weight[keep[i]];
    q.piece[i] = all.piece[keep[i]];
    q.t[i] = all.t[keep[i]];
  }
  cached.put("edge.D1", generalized_cauchy_d1(refined, q.w));
  cached.put("edge.S", theta_sampling(refined, q));
  Eigen::MatrixXi edge(q.w.size(), 1);
  for (Eigen::Index i = 0; i < q.w.size(); ++i) edge(i, 0) = refined.edge[q.piece[i]];
  cached.put("edge.index", edge);
}

std::string conformal_derivative_samples_mismatch(const Blob& cached, int64_t points, int64_t k_columns,
                                                  int64_t singular, int64_t edges) {
  if (std::string m = cached.mismatch<Eigen::MatrixXcd>("D1", -1, k_columns); !m.empty()) return m;
  if (cached.rows("D1") > points) return "entry 'D1' has more rows than there are points";
  if (std::string m = cached.mismatch<Eigen::MatrixXcd>("edge.D1", -1, k_columns); !m.empty()) return m;
  // edge.S samples theta (2p: theta^- and theta^+ of each singular vertex) at the edge samples, one
  // row per row of edge.D1: a frame multiplies it by theta and walks both products together.
  if (std::string m = cached.mismatch<Eigen::MatrixXd>("edge.S", cached.rows("edge.D1"), 2 * singular); !m.empty()) return m;
  if (std::string m = cached.mismatch<Eigen::MatrixXi>("edge.index", cached.rows("edge.D1"), -1); !m.empty()) return m;
  const Eigen::MatrixXi e = cached.get_i("edge.index");
  if (e.size() > 0 && (e.minCoeff() < 0 || e.maxCoeff() >= edges)) return "entry 'edge.index' names an edge the cage does not have";
  return "";
}

ConformalDerivativeSamples get_conformal_derivative_samples(const Blob& cached) {
  ConformalDerivativeSamples s;
  s.D1 = cached.get_cd("D1");
  s.edge_D1 = cached.get_cd("edge.D1");
  s.edge_S = cached.get_d("edge.S");
  s.edge_index = cached.get_i("edge.index").col(0);
  return s;
}

void add_conformal_derivative_figures(const ConformalDerivativeSamples& s, const Eigen::VectorXcd& c,
                                      const Eigen::VectorXd& theta, Eigen::Index edges, nlohmann::json& quality) {
  if (s.D1.rows() > 0) {
    const Eigen::ArrayXd d = (s.D1 * c).array().abs();
    quality["min_abs_derivative"] = d.minCoeff();
    quality["max_abs_derivative"] = d.maxCoeff();
  }
  // The mapped boundary's direction against the prescribed one, per original edge, in degrees: where
  // both ends of an edge are singular and theta is constant along it (a straight target edge), this
  // is the deviation of the image edge from a straight line with the prescribed direction.
  const Eigen::VectorXcd fp = s.edge_D1 * c;
  const Eigen::VectorXd prescribed = s.edge_S * theta;
  std::vector<double> per_edge(static_cast<size_t>(edges), 0.0);
  for (Eigen::Index i = 0; i < fp.size(); ++i) {
    const double dev = std::abs(std::remainder(std::arg(fp[i]) - prescribed[i], 2 * kPi)) / (kPi / 180);
    double& e = per_edge[static_cast<size_t>(s.edge_index[i])];
    e = std::max(e, dev);
  }
  quality["edge_direction_error_deg"] = per_edge;
  quality["edge_direction_error_deg_max"] = *std::max_element(per_edge.begin(), per_edge.end());
}

}  // namespace deform
