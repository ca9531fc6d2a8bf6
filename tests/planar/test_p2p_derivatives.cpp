// P2P derivative handles (thesis 3.3.2): g'(h) prescribed as soft rows of the least squares. Oracles:
// g' measured by central finite differences of g itself (no derivative coordinates), the identity
// (which meets every position and every derivative 1 with g'' = 0), and the matrix without handles.
#include <catch2/catch.hpp>

#include "fixtures.hpp"
#include "planar/cauchy_green.hpp"
#include "planar/p2p.hpp"

using namespace deform;
using deform::test::cd;

namespace {

/// g'(h) of g = C(z) c by a central difference of step 1e-3 px along x (g is holomorphic, so the x
/// derivative is g'); its error is O(h^2 g''') ~ 1e-7 here.
cd finite_difference_derivative(const Cage& cage, const Eigen::VectorXcd& c, cd h) {
  const double step = 1e-3;
  Eigen::VectorXcd z(2);
  z << h + step, h - step;
  const Eigen::VectorXcd g = cauchy_green(cage, z) * c;
  return (g[0] - g[1]) / (2 * step);
}

}  // namespace

TEST_CASE("P2P derivative handles: the prescribed g' is met as lambda -> 0", "[p2p]") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::VectorXcd r = test::points_inside(cage, 6, 5.0, 3);
  Eigen::VectorXcd q = r;
  for (long i = 0; i < q.size(); ++i) q[i] += cd(10 * std::cos(i * 1.7), 8 * std::sin(i * 2.3));
  // handles at controls 1 and 4: turned by 30 and -50 degrees, scaled by 1.5 and 0.7
  Eigen::VectorXcd h(2), d(2);
  h << r[1], r[4];
  d << 1.5 * std::exp(cd(0, 30 * M_PI / 180)), 0.7 * std::exp(cd(0, -50 * M_PI / 180));
  Eigen::VectorXcd qd(r.size() + 2);
  qd << q, d;
  const auto misses = [&](double lambda, double& position, double& derivative) {
    const Eigen::VectorXcd c = p2p_matrix(cage, r, h, 1.0, lambda, 16) * qd;
    position = (cauchy_green(cage, r) * c - q).cwiseAbs().maxCoeff();
    derivative = 0;
    for (int j = 0; j < 2; ++j)
      derivative = std::max(derivative, std::abs(finite_difference_derivative(cage, c, h[j]) - d[j]) / std::abs(d[j]));
  };
  // measured: lambda 1e-4 -> 22 px and 1.4e-2, 1e-6 -> 6.0 px and 3.1e-4, 1e-8 -> 0.031 px and
  // 1.8e-6, 1e-9 -> 3.1e-4 px and 1.3e-7 (a turned and scaled g' needs a large g'' near the handle,
  // so the smoothness term lets go later than for positions alone)
  double last = INFINITY;
  for (const double lambda : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
    double pos = 0, der = 0;
    misses(lambda, pos, der);
    INFO("lambda " << lambda << ": position miss " << pos << " px, relative derivative miss " << der);
    CHECK(der < last);  // converging
    last = der;
    if (lambda == 1e-9) {
      CHECK(der < 1e-5);
      CHECK(pos < 1e-2);
    }
  }
  // a large smoothness weight trades the derivative away: the handle is what turns g' there
  double pos = 0, der = 0;
  misses(1.0, pos, der);
  CHECK(der > 100 * last);
}

TEST_CASE("P2P derivative handles: precision, and no handle is the matrix of old bit for bit", "[p2p]") {
  const Cage cage = make_cage(test::giraffe_points(), "");
  const Eigen::VectorXcd r = test::points_inside(cage, 7, 3.0, 99);
  const Eigen::VectorXcd h = r.head(3);
  for (const double lambda : {1e-4, 0.1}) {
    INFO("lambda " << lambda);
    const Eigen::MatrixXcd N = p2p_matrix(cage, r, h, 2.0, lambda, 16);
    REQUIRE(N.rows() == cage.z.size());
    REQUIRE(N.cols() == r.size() + h.size());
    // the identity: positions r, derivatives 1 -> c = z exactly (a least-squares solution of residual 0)
    Eigen::VectorXcd id(r.size() + h.size());
    id << r, Eigen::VectorXcd::Ones(h.size());
    CHECK((N * id - cage.z).cwiseAbs().maxCoeff() < 1e-9 * cage_scale(cage));
    // constants: positions 1, derivatives 0 -> c = 1
    Eigen::VectorXcd one(r.size() + h.size());
    one << Eigen::VectorXcd::Ones(r.size()), Eigen::VectorXcd::Zero(h.size());
    CHECK((N * one - Eigen::VectorXcd::Ones(cage.z.size())).cwiseAbs().maxCoeff() < 1e-9);
    // without handles: exactly the positional matrix (same rows, same solve)
    const Eigen::MatrixXcd plain = p2p_matrix(cage, r, lambda);
    const Eigen::MatrixXcd none = p2p_matrix(cage, r, Eigen::VectorXcd(), 1.0, lambda, 16);
    CHECK(none == plain);
  }
  // more boundary samples change the smoothness quadrature, not the precision
  const Eigen::MatrixXcd fine = p2p_matrix(cage, r, Eigen::VectorXcd(), 1.0, 1e-3, 40);
  CHECK((fine * r - cage.z).cwiseAbs().maxCoeff() < 1e-9 * cage_scale(cage));
  CHECK((fine - p2p_matrix(cage, r, 1e-3)).cwiseAbs().maxCoeff() > 0);
}
