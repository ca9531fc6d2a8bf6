#include "conformal/angle_prescription.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "planar/cage.hpp"

namespace deform {
namespace {
using cd = std::complex<double>;

long singular_position(const Eigen::VectorXi& singular, int vertex) {
  for (long i = 0; i < singular.size(); ++i)
    if (singular[i] == vertex) return i;
  return -1;
}
}  // namespace

Eigen::VectorXd theta_from_handles(const Cage& cage, const Eigen::VectorXi& singular,
                                   const std::vector<RotationalHandle>& handles, const std::string& where) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(2 * singular.size());
  std::vector<char> used(singular.size(), 0);
  for (size_t h = 0; h < handles.size(); ++h) {
    const RotationalHandle& hd = handles[h];
    std::ostringstream m;
    const long i = singular_position(singular, hd.vertex);
    if (hd.vertex < 0 || hd.vertex >= cage.z.size()) {
      m << "handle " << h << ": vertex " << hd.vertex << " is outside the cage's vertex range 0.." << cage.z.size() - 1;
      throw InputError(where, m.str());
    }
    if (i < 0) {
      m << "handle " << h << ": vertex " << hd.vertex << " is not a singular vertex";
      throw InputError(where, m.str());
    }
    if (used[i]) {
      m << "handle " << h << ": vertex " << hd.vertex << " has a second handle";
      throw InputError(where, m.str());
    }
    if (!std::isfinite(hd.rotate) || !std::isfinite(hd.open)) {
      m << "handle " << h << ": rotate and open must be finite";
      throw InputError(where, m.str());
    }
    used[i] = 1;
    // the corner's interior angle is pi - (turn + theta^+ - theta^-): opening by w lowers the jump
    theta[2 * i] = hd.rotate + 0.5 * hd.open;
    theta[2 * i + 1] = hd.rotate - 0.5 * hd.open;
  }
  return theta;
}

Eigen::VectorXd target_edge_rotations(const Cage& cage, const Eigen::VectorXcd& target) {
  const long n = cage.z.size();
  Eigen::VectorXcd E(n), T(n);
  for (long e = 0; e < n; ++e) {
    E[e] = cage.z[(e + 1) % n] - cage.z[e];
    T[e] = target[(e + 1) % n] - target[e];
  }
  // edge 0 the short way, every next edge by the difference of the turning angles at their vertex
  Eigen::VectorXd rot(n);
  rot[0] = std::arg(T[0] / E[0]);
  for (long e = 1; e < n; ++e) rot[e] = rot[e - 1] + std::arg(T[e] / T[e - 1]) - std::arg(E[e] / E[e - 1]);
  return rot;
}

Eigen::VectorXd theta_from_target_cage(const Cage& cage, const Eigen::VectorXi& singular,
                                       const Eigen::VectorXcd& target, const Eigen::VectorXd& tension,
                                       const std::string& where) {
  const long n = cage.z.size();
  std::ostringstream m;
  if (target.size() != n) {
    m << "the target cage has " << target.size() << " vertices; the cage has " << n;
    throw InputError(where, m.str());
  }
  if (!target.allFinite()) throw InputError(where, "the target cage has a non-finite coordinate");
  if (tension.size() != 0 && tension.size() != n) {
    m << "has " << tension.size() << " tensions; the cage has " << n << " edges";
    throw InputError(where, m.str());
  }
  for (long e = 0; e < tension.size(); ++e)
    if (std::isnan(tension[e]) || tension[e] < 0) {
      m << "tension " << e << " must be a number >= 0 (or absent for a straight edge)";
      throw InputError(where, m.str());
    }
  const double tol = 1e-12 * std::max(cage_scale(cage), (target.real().maxCoeff() - target.real().minCoeff()) +
                                                            (target.imag().maxCoeff() - target.imag().minCoeff()));
  Eigen::VectorXcd E(n), T(n);
  for (long e = 0; e < n; ++e) {
    E[e] = cage.z[(e + 1) % n] - cage.z[e];
    T[e] = target[(e + 1) % n] - target[e];
    if (std::abs(T[e]) <= tol) {
      m << "target edge " << e << " (vertices " << e << ", " << (e + 1) % n << ") has zero length";
      throw InputError(where, m.str());
    }
  }
  Eigen::VectorXd turn_target(n);
  for (long v = 0; v < n; ++v) turn_target[v] = std::arg(T[v] / T[(v + n - 1) % n]);
  const Eigen::VectorXd rot = target_edge_rotations(cage, target);
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(n);
  for (long e = 0; e < tension.size(); ++e)
    if (std::isfinite(tension[e])) beta[e] = (turn_target[e] + turn_target[(e + 1) % n]) / (4 * (1 + tension[e]));
  Eigen::VectorXd theta(2 * singular.size());
  for (long i = 0; i < singular.size(); ++i) {
    const long v = singular[i], in = (v + n - 1) % n;
    theta[2 * i] = rot[in] + beta[in];  // end of the incoming edge
    theta[2 * i + 1] = rot[v] - beta[v];  // start of the outgoing edge
  }
  return theta;
}

std::vector<int> changed_corners(const Cage& cage, const Eigen::VectorXi& singular,
                                 const std::vector<Eigen::VectorXd>& keys, double threshold) {
  std::vector<int> corners;
  for (long i = 0; i < singular.size(); ++i) {
    const long v = singular[i];
    const double alpha = interior_angle(cage.z, v);
    double worst = 0;
    for (const Eigen::VectorXd& th : keys)
      if (th.size() == 2 * singular.size()) worst = std::max(worst, std::abs(th[2 * i + 1] - th[2 * i]) / alpha);
    if (worst > threshold) corners.push_back(static_cast<int>(v));
  }
  return corners;
}

std::vector<double> vanishing_exponents(const Cage& cage, const Eigen::VectorXi& singular,
                                        const std::vector<Eigen::VectorXd>& keys, double threshold) {
  const long n = cage.z.size();
  std::vector<double> gamma(static_cast<size_t>(n), 0.0);
  for (long i = 0; i < singular.size(); ++i) {
    const long v = singular[i];
    const double alpha = interior_angle(cage.z, v);
    for (const Eigen::VectorXd& th : keys)
      if (th.size() == 2 * singular.size())
        gamma[static_cast<size_t>(v)] = std::max(gamma[static_cast<size_t>(v)], -(th[2 * i + 1] - th[2 * i]) / alpha);
  }
  for (double& g : gamma)
    if (!(g > threshold)) g = 0;
  return gamma;
}

}  // namespace deform
