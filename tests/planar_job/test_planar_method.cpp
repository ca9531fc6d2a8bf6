#include <catch2/catch.hpp>

#include <complex>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "planar_job/planar_inputs.hpp"
#include "planar_job/planar_methods.hpp"

using namespace deform;
using nlohmann::json;

namespace {

json square_job(const std::string& method) {
  const json cage = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  json j = {{"kind", "planar"}, {"cage", {{"points", cage}}}, {"method", method}, {"output", {{"mesh", "out/p.####.obj"}}}};
  if (method == "p2p" || method == "mls") {
    j["controls"] = {{20, 20}, {80, 30}, {50, 70}};
    j["keys"] = {{{"frame", 1}, {"controls", {{20, 20}, {80, 30}, {50, 70}}}},
                 {{"frame", 11}, {"controls", {{20, 20}, {90, 30}, {50, 70}}}}};
  } else {
    j["keys"] = {{{"frame", 1}, {"cage", cage}}, {{"frame", 11}, {"cage", {{0, 0}, {120, 0}, {100, 100}, {0, 100}}}}};
  }
  return j;
}

Job parse(const json& j) { return parse_job(j.dump(), "job.json", "."); }

// The message of the JobError that reading the method's fields (and binding them to the cage) throws.
std::string method_error(const json& j) {
  try {
    load_planar_inputs(parse(j));
  } catch (const JobError& e) {
    CHECK(e.exit_code() == kExitBadJob);
    return e.what();
  }
  return "";
}
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string key_of(const Job& job) {
  PlanarInputs in = load_planar_inputs(job);
  ContentHash h;
  in.method->hash(h);
  return h.hex();
}

}  // namespace

TEST_CASE("a method reads its keys: target cages oriented like the cage, interpolated linearly") {
  json j = square_job("cauchy-green");
  j["cage"]["points"] = {{0, 100}, {100, 100}, {100, 0}, {0, 0}};  // clockwise: reversed by make_cage
  j["keys"] = {{{"frame", 1}, {"cage", {{0, 100}, {100, 100}, {100, 0}, {0, 0}}}},
               {{"frame", 11}, {"cage", {{0, 100}, {100, 100}, {100, 0}, {20, 0}}}}};
  PlanarInputs in = load_planar_inputs(parse(j));
  REQUIRE(in.cage.was_clockwise);
  Blob cached;
  in.method->precompute(Eigen::VectorXcd::Constant(1, {50, 40}), cached);
  json summary, q;
  in.method->load(cached, summary);
  // Input vertex 3 (0, 0) is cage vertex 0 after the reversal; at frame 6 it is halfway to (20, 0).
  const Eigen::VectorXcd c = in.method->coefficients(6, q);
  CHECK(std::abs(c[0] - std::complex<double>(10, 0)) < 1e-12);
  CHECK(std::abs(in.method->coefficients(-5, q)[0] - std::complex<double>(0, 0)) < 1e-12);   // held before
  CHECK(std::abs(in.method->coefficients(99, q)[0] - std::complex<double>(20, 0)) < 1e-12);  // and after
  CHECK(q.contains("fit_mean"));
  CHECK(q.contains("min_abs_derivative"));
}

TEST_CASE("key interpolation of angles is linear and unwrapped: 3 full turns pass through every angle") {
  const std::vector<double> frames = {1, 13};
  const std::vector<Eigen::VectorXd> theta = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 6 * M_PI)};
  const std::vector<KeyInterpolation> linear;  // the default
  // Frame f sits at 6 pi (f - 1) / 12: a half turn every 2 frames, never reduced modulo 2 pi.
  for (int f = 1; f <= 13; ++f) CHECK(interpolate_keyed(frames, theta, linear, f)[0] == Approx(M_PI * (f - 1) / 2));
  CHECK(interpolate_keyed(frames, theta, linear, 0)[0] == 0);
  CHECK(interpolate_keyed(frames, theta, linear, 20)[0] == Approx(6 * M_PI));
}

TEST_CASE("each method's share of the cache key changes with each of its parameters") {
  const std::string cg = key_of(parse(square_job("cauchy-green")));
  json sz = square_job("szego");
  const std::string s16 = key_of(parse(sz));
  sz["szego"] = {{"samples_per_edge", 24}};
  CHECK(key_of(parse(sz)) != s16);
  CHECK(s16 != cg);
  json p2p = square_job("p2p");
  const std::string p = key_of(parse(p2p));
  p2p["lambda"] = 1e-2;
  CHECK(key_of(parse(p2p)) != p);
  p2p = square_job("p2p");
  p2p["controls"][1] = {81, 30};
  p2p["keys"][0]["controls"][1] = {81, 30};
  CHECK(key_of(parse(p2p)) != p);
  json mls = square_job("mls");
  const std::string m = key_of(parse(mls));
  CHECK(m != p);
  mls["alpha"] = 2.0;
  CHECK(key_of(parse(mls)) != m);
  // Keys are per frame, not part of the precompute: another target leaves the key unchanged.
  json cg2 = square_job("cauchy-green");
  cg2["keys"][1]["cage"][1] = {130, 0};
  CHECK(key_of(parse(cg2)) == cg);
}

TEST_CASE("a method's fields and key contents are checked by its unit, with the JSON path") {
  SECTION("a point of the wrong length, deep in an array") {
    json j = square_job("cauchy-green");
    j["keys"][1]["cage"][2] = {100, 100, 3};
    CHECK(contains(method_error(j), "/keys/1/cage/2: expected 2 numbers, found 3"));
  }
  SECTION("a target cage with a different vertex count") {
    json j = square_job("szego");
    j["keys"][1]["cage"].erase(3);
    CHECK(contains(method_error(j), "/keys/1/cage: has 3 vertices; the cage has 4"));
  }
  SECTION("null is not a number") {
    json j = square_job("cauchy-green");
    j["keys"][0]["cage"][0][0] = nullptr;
    CHECK(contains(method_error(j), "/keys/0/cage/0/0: expected a number, found null"));
  }
  SECTION("p2p without control points") {
    json j = square_job("cauchy-green");
    j["method"] = "p2p";
    CHECK(contains(method_error(j), "/controls: required field is missing"));
  }
  SECTION("control points given to a cage method are an unknown field") {
    json j = square_job("cauchy-green");
    j["controls"] = {{20, 20}};
    CHECK(contains(method_error(j), "/controls: unknown field"));
  }
  SECTION("a typo'd field of the job") {
    json j = square_job("p2p");
    j["lamda"] = 0.1;
    CHECK(contains(method_error(j), "/lamda: unknown field"));
  }
  SECTION("an unknown field inside a key") {
    json j = square_job("mls");
    j["keys"][1]["cage"] = j["keys"][1]["controls"];
    CHECK(contains(method_error(j), "/keys/1/cage: unknown field"));
  }
  SECTION("a control point outside the cage") {
    json j = square_job("p2p");
    j["controls"][1] = {180, 30};
    CHECK(contains(method_error(j), "/controls/1: control point lies outside the cage"));
  }
  SECTION("key targets of another count") {
    json j = square_job("mls");
    j["keys"][1]["controls"].erase(2);
    CHECK(contains(method_error(j), "/keys/1/controls: has 2 targets; there are 3 control points"));
  }
  SECTION("szego samples out of range") {
    json j = square_job("szego");
    j["szego"] = {{"samples_per_edge", 1}};
    CHECK(contains(method_error(j), "/szego/samples_per_edge: expected 2..4096"));
  }
}

namespace {

// square_job with three keys (frames 1, 5, 11) whose changes differ, so that a smooth curve through
// them is no straight line; `mode` is the job's "interpolation" ("" for none: linear).
json three_key_job(const std::string& method, const std::string& mode) {
  json j = square_job(method);
  if (method == "p2p" || method == "mls") {
    j["keys"] = {{{"frame", 1}, {"controls", {{20, 20}, {80, 30}, {50, 70}}}},
                 {{"frame", 5}, {"controls", {{20, 20}, {90, 30}, {50, 70}}}},
                 {{"frame", 11}, {"controls", {{20, 20}, {90, 40}, {50, 70}}}}};
  } else {
    j["keys"] = {{{"frame", 1}, {"cage", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}},
                 {{"frame", 5}, {"cage", {{0, 0}, {120, 0}, {100, 100}, {0, 100}}}},
                 {{"frame", 11}, {"cage", {{0, 0}, {120, 20}, {100, 100}, {0, 100}}}}};
  }
  if (!mode.empty()) j["interpolation"] = mode;
  return j;
}

// The method's coefficients at `frames` (its precompute at a few points inside the square).
std::vector<Eigen::VectorXcd> coefficients_at(const json& j, const std::vector<int>& frames) {
  PlanarInputs in = load_planar_inputs(parse(j));
  Blob cached;
  Eigen::VectorXcd pts(3);
  pts << std::complex<double>(50, 40), std::complex<double>(30, 60), std::complex<double>(70, 20);
  in.method->precompute(pts, cached);
  json summary;
  in.method->load(cached, summary);
  std::vector<Eigen::VectorXcd> c;
  for (int f : frames) {
    json q;
    c.push_back(in.method->coefficients(f, q));
  }
  return c;
}

double max_difference(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

// Every method with keys (all but riemann) interpolates them through the job's mode: the keys are
// read once for all units (make_planar_method), so a unit cannot forget one.
TEST_CASE("every planar method interpolates its keys by the job's mode: step holds, smooth passes through the keys") {
  const std::vector<int> frames = {1, 3, 5, 8, 11};
  for (const std::string& method : planar_method_names()) {
    if (method == "riemann") continue;  // one frame, no keys
    INFO(method);
    const auto lin = coefficients_at(three_key_job(method, ""), frames);
    const auto lin2 = coefficients_at(three_key_job(method, "linear"), frames);
    const auto step = coefficients_at(three_key_job(method, "step"), frames);
    const auto smooth = coefficients_at(three_key_job(method, "smooth"), frames);
    for (size_t i = 0; i < frames.size(); ++i) CHECK(lin2[i] == lin[i]);  // "linear" is the default
    // step: frame 3 is key 1's frame, 8 is key 5's; on the keys it is the keys
    CHECK(step[1] == step[0]);
    CHECK(step[3] == step[2]);
    for (size_t i : {0u, 2u, 4u}) CHECK(step[i] == lin[i]);
    CHECK(max_difference(step[1], lin[1]) > 1e-6);
    // smooth: the keys exactly, and off the straight line between them
    for (size_t i : {0u, 2u, 4u}) CHECK(smooth[i] == lin[i]);
    CHECK(max_difference(smooth[1], lin[1]) > 1e-6);
    CHECK(max_difference(smooth[3], lin[3]) > 1e-6);
  }
}

// Cauchy-Green's coefficients are the interpolated target cage itself: the Catmull-Rom cubic through
// the keys' moving vertex, computed here, is the oracle.
TEST_CASE("smooth cage keys follow the Catmull-Rom cubic; a key's own mode overrides the job's") {
  const auto c = coefficients_at(three_key_job("cauchy-green", "smooth"), {2, 3, 4, 7});
  // Vertex 1 moves (100, 0) -> (120, 0) -> (120, 20) at frames 1, 5, 11.
  const std::complex<double> v0(100, 0), v1(120, 0), v2(120, 20);
  const std::complex<double> m0 = (v1 - v0) / 4.0, m1 = (v2 - v0) / 10.0, m2 = (v2 - v1) / 6.0;
  const auto hermite = [](double t, std::complex<double> a, std::complex<double> b, std::complex<double> ma,
                          std::complex<double> mb, double h) {
    return (2 * t * t * t - 3 * t * t + 1) * a + (t * t * t - 2 * t * t + t) * h * ma + (-2 * t * t * t + 3 * t * t) * b +
           (t * t * t - t * t) * h * mb;
  };
  CHECK(std::abs(c[0][1] - hermite(0.25, v0, v1, m0, m1, 4)) < 1e-12);
  CHECK(std::abs(c[1][1] - hermite(0.5, v0, v1, m0, m1, 4)) < 1e-12);
  CHECK(std::abs(c[2][1] - hermite(0.75, v0, v1, m0, m1, 4)) < 1e-12);
  CHECK(std::abs(c[3][1] - hermite(2.0 / 6, v1, v2, m1, m2, 6)) < 1e-12);
  // Key 0 steps, the job is smooth: 1 -> 5 holds key 0, 5 -> 11 stays smooth.
  json j = three_key_job("cauchy-green", "smooth");
  j["keys"][0]["interpolation"] = "step";
  const auto k = coefficients_at(j, {3, 7});
  CHECK(k[0][1] == v0);
  CHECK(k[1] == c[3]);
}

TEST_CASE("an unknown interpolation mode names its JSON path and the modes") {
  json j = three_key_job("p2p", "cubic");
  std::string m = method_error(j);
  CHECK(contains(m, "/interpolation: 'cubic' is not a key interpolation: expected linear, step or smooth"));
  j = three_key_job("conformal", "");
  j["keys"][2]["interpolation"] = "Step";
  m = method_error(j);
  CHECK(contains(m, "/keys/2/interpolation: 'Step' is not a key interpolation"));
}

// Linear and step keys give corners between the keys'; a smooth cubic can overshoot them. A square
// corner opened to 350 degrees at frames 2 and 12, from 90 at frame 1: the Catmull-Rom tangent at
// frame 2 carries the curve past 360 degrees after it, where no conformal map exists.
TEST_CASE("conformal: smooth keys whose cubic opens a corner past 360 degrees are refused at the mode") {
  json j = {{"kind", "planar"},
            {"method", "conformal"},
            {"cage", {{"points", {{0, 0}, {100, 0}, {100, 100}, {0, 100}}}}},
            {"singular", {0, 1, 2, 3}},
            {"refine", {{"mode", "uniform"}, {"pieces", 8}}},
            {"keys", {{{"frame", 1}, {"handles", json::array()}},
                      {{"frame", 2}, {"handles", {{{"vertex", 1}, {"open", 260}}}}},
                      {{"frame", 12}, {"handles", {{{"vertex", 1}, {"open", 260}}}}}}},
            {"output", {{"mesh", "out/p.####.obj"}}}};
  CHECK(method_error(j).empty());  // linear: every frame between 90 and 350 degrees
  j["keys"][0]["interpolation"] = "smooth";
  CHECK(method_error(j).empty());  // the first segment's cubic stays within its keys
  j["interpolation"] = "smooth";
  const std::string m = method_error(j);
  CHECK(contains(m, "/interpolation: smooth keys overshoot at frame "));
  CHECK(contains(m, "the corner at vertex 1"));
  j.erase("interpolation");
  j["keys"][1]["interpolation"] = "smooth";
  CHECK(contains(method_error(j), "/keys/1/interpolation: smooth keys overshoot"));
  // A segment of two billion frames is checked at its extremes, not frame by frame.
  j["keys"][2]["frame"] = 2000000000;
  CHECK(contains(method_error(j), "/keys/1/interpolation: smooth keys overshoot"));
  // Keys whose cubic stays within (0, 360] pass: the same corner opened to 260 and 200 degrees.
  j["keys"][1]["handles"][0]["open"] = 170;
  j["keys"][2]["handles"][0]["open"] = 110;
  j["keys"][2]["frame"] = 12;
  CHECK(method_error(j).empty());
}
