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
  const std::vector<int> frames = {1, 13};
  const std::vector<Eigen::VectorXd> theta = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, 6 * M_PI)};
  // Frame f sits at 6 pi (f - 1) / 12: a half turn every 2 frames, never reduced modulo 2 pi.
  for (int f = 1; f <= 13; ++f) CHECK(interpolate_keys(frames, theta, f)[0] == Approx(M_PI * (f - 1) / 2));
  CHECK(interpolate_keys(frames, theta, 0)[0] == 0);
  CHECK(interpolate_keys(frames, theta, 20)[0] == Approx(6 * M_PI));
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
