#include "planar/boundary_samples.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace deform {

BoundarySamples sample_boundary(const Cage& cage, double per_edge, int min_per_edge) {
  const long n = cage.z.size();
  per_edge = std::max(1.0, per_edge);
  min_per_edge = std::max(1, min_per_edge);
  double perimeter = 0;
  for (long j = 0; j < n; ++j) perimeter += std::abs(cage.z[(j + 1) % n] - cage.z[j]);
  const double spacing = perimeter / (per_edge * n);
  std::vector<int> count(n);
  long k = 0;
  for (long j = 0; j < n; ++j) {
    const double len = std::abs(cage.z[(j + 1) % n] - cage.z[j]);
    count[j] = std::max(min_per_edge, static_cast<int>(std::ceil(len / spacing - 1e-9)));
    k += count[j];
  }
  BoundarySamples s;
  s.w.resize(k);
  s.length.resize(k);
  s.edge.resize(k);
  s.t.resize(k);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(2 * k);
  long i = 0;
  for (long j = 0; j < n; ++j) {
    const long q = (j + 1) % n;
    const double len = std::abs(cage.z[q] - cage.z[j]);
    for (int a = 0; a < count[j]; ++a, ++i) {
      const double t = (a + 0.5) / count[j];  // midpoint rule: exact for linear data, never a vertex
      s.t[i] = t;
      s.edge[i] = static_cast<int>(j);
      s.length[i] = len / count[j];
      s.w[i] = (1 - t) * cage.z[j] + t * cage.z[q];
      trip.emplace_back(i, j, 1 - t);
      trip.emplace_back(i, q, t);
    }
  }
  s.H.resize(k, n);
  s.H.setFromTriplets(trip.begin(), trip.end());
  return s;
}

Eigen::VectorXcd sample_values(const BoundarySamples& s, const Eigen::VectorXcd& f) {
  const long n = f.size();
  Eigen::VectorXcd out(s.w.size());
  for (long i = 0; i < s.w.size(); ++i) {
    const long j = s.edge[i];
    out[i] = (1 - s.t[i]) * f[j] + s.t[i] * f[(j + 1) % n];
  }
  return out;
}

}  // namespace deform
