// g' of a planar frame (PlanarMethod::derivative, `deform export derivative`) for the holomorphic
// methods beyond cauchy-green and szego: p2p, conformal and riemann (plain, target_shape, inverse),
// against central finite differences of the method's own map, coordinates(z) c, the product the
// pipeline writes (K c), and against closed forms where the map is one.
//
// The finite differences: d_x = (g(z + h) - g(z - h)) / 2h and d_y = (g(z + ih) - g(z - ih)) / 2ih,
// both of which equal g'(z) for a holomorphic g, so their agreement also checks holomorphy. Step h =
// 1e-3 px on cages of 100-300 px: the truncation error is h^2 |g'''| / 6 with |g'''| <~ 6 |g'| / d^2
// (Koebe-type bound for a univalent map at distance d >= 10 px from the boundary), below 1e-8 |g'|;
// the rounding error is ~1e-16 |g| / h with |g| <= 1e3 px, about 1e-10. So a relative tolerance of
// 1e-6 leaves room for the maps' own evaluation noise (quadratures, Newton's stop at 1e-15 of the
// scale) while a wrong formula (a missing factor R, a chain rule of the wrong map) misses it by far.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "planar_job/planar_inputs.hpp"
#include "support/configs.hpp"

using namespace deform;
using nlohmann::json;
using cd = std::complex<double>;

namespace {

Job parse(const json& j) { return parse_job(j.dump(), "job.json", "."); }

/// A job's method, bound, precomputed and loaded: what the pipeline holds before its frames.
struct LoadedMethod {
  PlanarInputs in;
  explicit LoadedMethod(const json& j) : in(load_planar_inputs(parse(j))) {
    Blob cached;
    // one point inside (the centroid of the first three vertices: inside every cage used here)
    in.method->precompute(Eigen::VectorXcd::Constant(1, (in.cage.z[0] + in.cage.z[1] + in.cage.z[2]) / 3.0), cached);
    json summary;
    in.method->load(cached, summary);
  }
  Eigen::VectorXcd coefficients(int frame) const {
    json q;
    return in.method->coefficients(frame, q);
  }
  /// the frame's map at points, as the pipeline writes it: K c
  Eigen::VectorXcd map(const Eigen::VectorXcd& z, const Eigen::VectorXcd& c) const { return in.method->coordinates(z) * c; }
};

struct FdErrors {
  double x = 0, y = 0;  ///< max over the points of |d_x - g'| / |g'| and |d_y - g'| / |g'|
};

/// derivative() against both central differences of the frame's map at `points`.
FdErrors fd_errors(const LoadedMethod& m, int frame, const Eigen::VectorXcd& points, double h = 1e-3) {
  REQUIRE(m.in.method->offers_derivative());
  const Eigen::VectorXcd c = m.coefficients(frame);
  const Eigen::VectorXcd d = m.in.method->derivative(points, frame);
  const cd ih(0, h);
  const Eigen::VectorXcd gx = (m.map(points.array() + h, c) - m.map(points.array() - h, c)) / (2 * h);
  const Eigen::VectorXcd gy = (m.map(points.array() + ih, c) - m.map(points.array() - ih, c)) / (2.0 * ih);
  REQUIRE(d.allFinite());
  FdErrors e;
  e.x = ((gx - d).cwiseAbs().array() / d.cwiseAbs().array()).maxCoeff();
  e.y = ((gy - d).cwiseAbs().array() / d.cwiseAbs().array()).maxCoeff();
  return e;
}

Eigen::VectorXcd points_of(std::initializer_list<cd> p) {
  Eigen::VectorXcd z(static_cast<Eigen::Index>(p.size()));
  Eigen::Index i = 0;
  for (const cd& q : p) z[i++] = q;
  return z;
}

json xy(const Eigen::VectorXcd& z) {
  json a = json::array();
  for (Eigen::Index i = 0; i < z.size(); ++i) a.push_back({z[i].real(), z[i].imag()});
  return a;
}

const Eigen::VectorXcd kSquare = points_of({{0, 0}, {100, 0}, {100, 100}, {0, 100}});
// interior points of the square, 10 px or more from its boundary, none on a symmetry line
const Eigen::VectorXcd kInside = points_of({{30, 40}, {55, 62}, {71, 24}, {45, 83}, {12, 50}, {88, 88}});

/// A regular n-gon of radius r about c.
Eigen::VectorXcd polygon(int n, double r, cd c) {
  Eigen::VectorXcd z(n);
  for (int k = 0; k < n; ++k) z[k] = c + std::polar(r, 2 * M_PI * k / n);
  return z;
}

json p2p_job() {
  const Eigen::VectorXcd controls = points_of({{20, 20}, {80, 30}, {50, 70}, {25, 75}});
  return {{"kind", "planar"}, {"method", "p2p"}, {"cage", {{"points", xy(kSquare)}}}, {"controls", xy(controls)},
          {"keys", {{{"frame", 1}, {"controls", xy(controls)}},
                    {{"frame", 11}, {"controls", {{20, 20}, {95, 40}, {50, 70}, {15, 90}}}}}},
          {"output", {{"mesh", "out/p.####.obj"}}}};
}

json conformal_handles_job() {
  return {{"kind", "planar"}, {"method", "conformal"}, {"cage", {{"points", xy(kSquare)}}},
          {"singular", {0, 1, 2, 3}}, {"anchor", {{"point", {50, 50}}, {"target", {60, 40}}, {"scale", 1.3}}},
          {"refine", {{"mode", "uniform"}, {"pieces", 32}}},
          {"keys", {{{"frame", 1}, {"handles", json::array()}},
                    {{"frame", 6}, {"handles", {{{"vertex", 1}, {"rotate", 30}}, {{"vertex", 3}, {"open", 20}}}}}}},
          {"output", {{"mesh", "out/p.####.obj"}}}};
}

json riemann_job(const Eigen::VectorXcd& cage, cd centre) {
  return {{"kind", "planar"}, {"method", "riemann"}, {"cage", {{"points", xy(cage)}}},
          {"centre", {centre.real(), centre.imag()}}, {"refine", {{"mode", "uniform"}, {"pieces", 48}}},
          {"output", {{"mesh", "out/p.####.obj"}}}};
}

// The L of configs/l-to-l-riemann.json and points inside it, 10 px or more from its boundary.
const Eigen::VectorXcd kL = points_of({{100, 100}, {300, 100}, {300, 200}, {200, 200}, {200, 300}, {100, 300}});
const Eigen::VectorXcd kInsideL = points_of({{150, 150}, {130, 260}, {260, 140}, {185, 185}, {115, 115}, {170, 230}});

}  // namespace

TEST_CASE("p2p: g' is the derivative of the frame's map (finite differences); a similarity's is its factor") {
  SECTION("an interpolated frame of moved controls, with and without a derivative handle") {
    json j = p2p_job();
    for (int pass = 0; pass < 2; ++pass) {
      INFO("derivative handle: " << pass);
      const LoadedMethod m(j);
      for (int frame : {1, 6, 11}) {
        const FdErrors e = fd_errors(m, frame, kInside);
        CHECK(e.x < 1e-6);
        CHECK(e.y < 1e-6);
      }
      // the second pass: control 2 also prescribes g' (scale 1.4, turned 25 degrees) at frame 11
      j["derivatives"] = {{"controls", {2}}, {"weight", 1}};
      j["keys"][1]["derivatives"] = {{{"rotate", 25}, {"scale", 1.4}}};
    }
  }
  SECTION("controls moved by w = a z + b: g' = a everywhere (p2p reproduces an affine map exactly)") {
    const cd a = std::polar(1.7, 0.6), b(12, -30);
    json j = p2p_job();
    const Eigen::VectorXcd controls = points_of({{20, 20}, {80, 30}, {50, 70}, {25, 75}});
    j["keys"][1]["controls"] = xy((a * controls.array() + b).matrix());
    const LoadedMethod m(j);
    const Eigen::VectorXcd d = m.in.method->derivative(kInside, 11);
    CHECK((d.array() - a).abs().maxCoeff() < 1e-9);
    CHECK((m.in.method->derivative(kInside, 1).array() - 1.0).abs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("conformal: g' = D c is the derivative of the frame's map (finite differences); a similarity's is its factor") {
  SECTION("rotational handles placed by an anchor, both antiderivatives") {
    json j = conformal_handles_job();
    for (const char* anti : {"boundary-integral", "eq4.7"}) {
      INFO(anti);
      j["antiderivative"] = anti;
      const LoadedMethod m(j);
      for (int frame : {1, 4, 6}) {
        const FdErrors e = fd_errors(m, frame, kInside);
        CHECK(e.x < 1e-6);
        CHECK(e.y < 1e-6);
      }
      // the anchor prescribes |f'(point)| = scale
      CHECK(std::abs(m.in.method->derivative(points_of({{50, 50}}), 6)[0]) == Approx(1.3).epsilon(1e-9));
    }
  }
  SECTION("a target cage w = a z + b: theta = arg a on every edge, f' = a") {
    const cd a = std::polar(1.5, 0.4), b(30, -20);
    json j = {{"kind", "planar"}, {"method", "conformal"}, {"cage", {{"points", xy(kSquare)}}},
              {"refine", {{"mode", "uniform"}, {"pieces", 16}}},
              {"keys", {{{"frame", 1}, {"cage", xy(kSquare)}}, {{"frame", 3}, {"cage", xy((a * kSquare.array() + b).matrix())}}}},
              {"output", {{"mesh", "out/p.####.obj"}}}};
    const LoadedMethod m(j);
    CHECK((m.in.method->derivative(kInside, 3).array() - a).abs().maxCoeff() < 1e-8);
    CHECK((m.in.method->derivative(kInside, 1).array() - 1.0).abs().maxCoeff() < 1e-8);
    // frame 2: theta halfway (0.2 rad), the scale and translation fit to the halfway cage
    const Eigen::VectorXcd d2 = m.in.method->derivative(kInside, 2);
    CHECK((d2.array().arg() - 0.2).abs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("riemann: g' = R f' of the map each formula evaluates (finite differences); the disk onto itself has |g'| ~ 1") {
  json j = riemann_job(kSquare, {40, 55});
  j["normalise"] = {{"boundary_point", {100, 30}}};
  for (const char* formula : {"blend", "direct-eq4.9", "log-derivative"}) {
    INFO(formula);
    j["riemann_formula"] = formula;
    const LoadedMethod m(j);
    const FdErrors e = fd_errors(m, 1, kInside);
    CHECK(e.x < 1e-6);
    CHECK(e.y < 1e-6);
  }
  // A 96-gon inscribed in the circle of radius 100 about (200, 200): its Riemann map about the centre
  // is (z - c) / rho with rho between the inradius 100 cos(pi / 96) and 100, and the job draws it on
  // the disk of the polygon's area, R = 100 sqrt(sin(2 pi / 96) 96 / (2 pi)): |g'| = R / rho lies in
  // [R / 100, R / (100 cos(pi / 96))] = 1 -+ 6e-4 up to the fits' error; arg g' = 0 (f'(c) > 0 and the
  // polygon's symmetry).
  const LoadedMethod disk(riemann_job(polygon(96, 100, {200, 200}), {200, 200}));
  const Eigen::VectorXcd inner = points_of({{200, 200}, {230, 180}, {150, 260}, {260, 250}, {140, 150}, {200, 120}});  // |z - c| <= 80
  const Eigen::VectorXcd d = disk.in.method->derivative(inner, 1);
  const double R = 100 * std::sqrt(std::sin(2 * M_PI / 96) * 96 / (2 * M_PI));
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    CHECK(std::abs(d[i]) >= R / 100 - 1e-5);
    CHECK(std::abs(d[i]) <= R / (100 * std::cos(M_PI / 96)) + 1e-5);
    CHECK(std::abs(std::arg(d[i])) < 1e-3);
    // and the map is (z - c) / rho up to O((|z - c| / 100)^96) (the polygon's 96-fold symmetry): 5e-10 at 80
    CHECK(std::abs(d[i] - d[0]) < 1e-6);
  }
}

TEST_CASE("riemann target_shape: g' = f_A'(z) / B'(w); an L onto an L 1.5 times larger is the similarity, g' = 1.5") {
  json j = deform_test::read_json(deform_test::kConfigsDir / "l-to-l-riemann.json");
  j["refine"] = {{"mode", "uniform"}, {"pieces", 48}};
  j["output"] = {{"mesh", "out/p.####.obj"}};
  const LoadedMethod m(j);
  // not at the centre, whose image 0 B's inverse misplaces (the riemann inverse test says why)
  const FdErrors e = fd_errors(m, 1, kInsideL.tail(kInsideL.size() - 1));
  CHECK(e.x < 1e-6);
  CHECK(e.y < 1e-6);
  // B(1.5 (z - (150, 150)) + (400, 400)) = A(z) with the same normalisation: the composition is the
  // similarity, to the two Riemann maps' errors (the job's own test measures the positions)
  const Eigen::VectorXcd d = m.in.method->derivative(kInsideL, 1);
  CHECK((d.array() - 1.5).abs().maxCoeff() < 1e-3);
}

TEST_CASE("riemann inverse: g' = 1 / (R B'(w)), the reciprocal of the forward job's derivative at the image") {
  // B: the L of configs/disk-to-l-riemann.json, normalised at (300, 150). The forward job maps the L
  // onto the disk of radius R about its centre; the inverse job's disk is a 256-gon inscribed in that
  // circle, so inverse(forward(z)) = z and g_inv'(g_fwd(z)) g_fwd'(z) = 1.
  //
  // Not at the disk's centre: where the blend weighs in f_log (w < 1; 0.27 at this L's centre at 48
  // pieces), f_log is integrated from the nearest anchor a point sees, and neighbouring anchors'
  // integrals differ by the fits' error, so the blended B has jumps of that size (2e-5 on the disk)
  // and its inverse near 0 lands 2.8e-3 px from the centre; no derivative describes a jump.
  const double R = std::sqrt(std::abs(signed_area(kL)) / M_PI);
  const Eigen::VectorXcd z = kInsideL.tail(kInsideL.size() - 1);
  for (const char* formula : {"direct-eq4.9", "blend"}) {
    INFO(formula);
    json fwd = riemann_job(kL, {150, 150});
    fwd["normalise"] = {{"boundary_point", {300, 150}}};
    fwd["riemann_formula"] = formula;
    const LoadedMethod forward(fwd);
    json inv = riemann_job(polygon(256, R, {150, 150}), {150, 150});
    inv["inverse"] = true;
    inv["target_shape"] = {{"points", xy(kL)}, {"centre", {150, 150}}, {"boundary_point", {300, 150}}};
    inv["riemann_formula"] = formula;
    const LoadedMethod inverse(inv);
    const Eigen::VectorXcd w = forward.map(z, forward.coefficients(1));
    const FdErrors e = fd_errors(inverse, 1, w);
    const Eigen::VectorXcd product = inverse.in.method->derivative(w, 1).array() * forward.in.method->derivative(z, 1).array();
    if (std::string(formula) == "direct-eq4.9") {  // eq. 4.9 everywhere: B holomorphic, exact to Newton's stop
      CHECK(e.x < 1e-6);
      CHECK(e.y < 1e-6);
      CHECK((product.array() - 1.0).abs().maxCoeff() < 1e-9);
    } else {
      // in the blend's switch band B is no exact holomorphic function: its z-derivative has the term
      // (f_direct - f_log) dw/dz, below 5% of |f'| (riemann_map.hpp's bound); here it is 1e-4
      CHECK(e.x < 1e-3);
      CHECK(e.y < 1e-3);
      CHECK((product.array() - 1.0).abs().maxCoeff() < 1e-3);
    }
  }
}

TEST_CASE("harmonic and mls offer no derivative (their maps are no holomorphic function of z)") {
  for (const char* method : {"harmonic", "mls"}) {
    INFO(method);
    json j = {{"kind", "planar"}, {"method", method}, {"cage", {{"points", xy(kSquare)}}}, {"output", {{"mesh", "out/p.####.obj"}}}};
    if (std::string(method) == "mls") {
      j["controls"] = {{20, 20}, {80, 30}, {50, 70}};
      j["keys"] = {{{"frame", 1}, {"controls", j["controls"]}}};
    } else {
      j["keys"] = {{{"frame", 1}, {"cage", xy(kSquare)}}};
    }
    CHECK_FALSE(load_planar_inputs(parse(j)).method->offers_derivative());
  }
}
