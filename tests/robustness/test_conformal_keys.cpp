// Conformal keys beyond positions: a keyed anchor (target and scale per key) and target-cage keys with
// an explicit winding (edge_angles), so one key step turns a part by full turns. Oracles: f_k =
// T_k + s_k e^{i phi_k} (f_1 - P), which holds exactly for the discretised map too (f' of frame k is
// that of frame 1 times s_k e^{i phi_k} / s_1: the antiderivative fit is linear in f'), with phi_k
// the intermediate angle of the key step and T_k, s_k the blended anchor in closed form.
#include "robustness/robust_harness.hpp"
#include "support/scratch.hpp"

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace robust;
using nlohmann::json;
using deform_test::fresh_dir;
using deform_test::has;
using cd = std::complex<double>;

namespace {

/// The vertices of an OBJ the planar pipeline wrote, as points x + i y.
std::vector<cd> obj_points(const fs::path& p) {
  std::istringstream in(read_bytes(p));
  std::vector<cd> v;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) == 0) {
      std::istringstream l(line.substr(2));
      double x = 0, y = 0;
      l >> x >> y;
      v.emplace_back(x, y);
    }
  return v;
}

const json kSquare = {{100, 100}, {300, 100}, {300, 300}, {100, 300}};
const cd kCentre(200, 200);

json square_job() {
  return {{"kind", "planar"}, {"method", "conformal"}, {"cage", {{"points", kSquare}}},
          {"anchor", {{"point", {200, 200}}, {"target", {200, 200}}, {"scale", 1}}},
          {"refine", {{"mode", "uniform"}, {"pieces", 16}}}, {"density", 10},
          {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
}

/// max |frame k - (T + s e^{i phi} (frame 1 - P))| over the written vertices.
double miss(const fs::path& dir, int k, cd T, double s, double phi) {
  const std::vector<cd> a = obj_points(dir / "out" / "m.0001.obj"), b = obj_points(dir / "out" / ("m.000" + std::to_string(k) + ".obj"));
  REQUIRE(a.size() == b.size());
  REQUIRE(!a.empty());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(b[i] - (T + s * std::polar(1.0, phi) * (a[i] - kCentre))));
  return worst;
}

}  // namespace

TEST_CASE("a target-cage key turning the cage by 2 pi or 4 pi passes through the intermediate angles", "[conformal][winding]") {
  const fs::path dir = fresh_dir("conformal-winding");
  for (const int turns : {1, 2}) {
    INFO("turns " << turns);
    json j = square_job();
    j["keys"] = {{{"frame", 1}, {"cage", kSquare}},
                 {{"frame", 5}, {"cage", kSquare}, {"edge_angles", {360 * turns, 360 * turns, 360 * turns, 360 * turns}}}};
    const Run r = run_job_json(dir, j, "run");
    INFO(r.out);
    REQUIRE(r.code == 0);
    const json report = json::parse(read_bytes(dir / "out" / "report.json"));
    // frame 1 is (close to) the identity; frames 2..4 turn it by turns * 90, 180, 270 degrees
    const std::vector<cd> first = obj_points(dir / "out" / "m.0001.obj");
    for (int k = 2; k <= 5; ++k) {
      const double phi = 2 * M_PI * turns * (k - 1) / 4.0;
      INFO("frame " << k);
      CHECK(miss(dir, k, kCentre, 1, phi) < 1e-6 * 200);
      // the map's boundary edges follow the prescription (error against theta, degrees)
      CHECK(report["frames"][k - 1]["quality"]["edge_direction_error_deg_max"].get<double>() < 1.0);
    }
    // a half turn is visibly not the identity: the bottom-left corner goes to the top right
    CHECK(miss(dir, turns == 1 ? 3 : 2, kCentre, 1, 0) > 100);
  }
  // the same keys without edge_angles: the short way, no turn at all
  json j = square_job();
  j["keys"] = {{{"frame", 1}, {"cage", kSquare}}, {{"frame", 5}, {"cage", kSquare}}};
  REQUIRE(run_job_json(dir, j, "run").code == 0);
  CHECK(miss(dir, 3, kCentre, 1, 0) < 1e-6 * 200);
}

TEST_CASE("a keyed anchor moves and scales a handle-driven shape over time", "[conformal][anchor]") {
  const fs::path dir = fresh_dir("conformal-anchor-keys");
  json j = square_job();
  j["singular"] = {0, 1, 2, 3};
  j["keys"] = {{{"frame", 1}, {"handles", json::array()}},
               {{"frame", 3}, {"handles", json::array()}, {"anchor", {{"target", {260, 180}}, {"scale", 4}}}}};
  const Run r = run_job_json(dir, j, "run");
  INFO(r.out);
  REQUIRE(r.code == 0);
  // linear keys: the target halfway, the scale halfway in its logarithm (sqrt(1 * 4) = 2)
  CHECK(miss(dir, 2, cd(230, 190), 2, 0) < 1e-6 * 400);
  CHECK(miss(dir, 3, cd(260, 180), 4, 0) < 1e-6 * 800);
  // step keys: frame 2 holds key 1
  j["interpolation"] = "step";
  REQUIRE(run_job_json(dir, j, "run").code == 0);
  CHECK(miss(dir, 2, kCentre, 1, 0) < 1e-6 * 200);
}

TEST_CASE("conformal keys: a winding that disagrees with its cage and bad keyed anchors are refused", "[conformal]") {
  const fs::path dir = fresh_dir("conformal-keys-refused");
  json j = square_job();
  const auto keyed = [&](const json& second) {
    json k = j;
    k["keys"] = {{{"frame", 1}, {"cage", kSquare}}, second};
    return k;
  };
  // the cage is not turned: 90 degrees is not congruent to 0 modulo 360
  check_refused(dir, keyed({{"frame", 3}, {"cage", kSquare}, {"edge_angles", {90, 90, 90, 90}}}), "/keys/1/edge_angles/0");
  // edge 1 winds no turn where edge 0 winds one
  check_refused(dir, keyed({{"frame", 3}, {"cage", kSquare}, {"edge_angles", {360, 0, 0, 0}}}), "/keys/1/edge_angles/1");
  check_refused(dir, keyed({{"frame", 3}, {"cage", kSquare}, {"edge_angles", {360, 360}}}), "/keys/1/edge_angles");
  check_refused(dir, keyed({{"frame", 3}, {"cage", kSquare}, {"edge_angles", {1e300, 0, 0, 0}}}), "/keys/1/edge_angles/0");
  // a square turned by 90 degrees: 90 + 360 agrees; -270 too
  const json turned = {{300, 100}, {300, 300}, {100, 300}, {100, 100}};
  CHECK(run_job_json(dir, keyed({{"frame", 3}, {"cage", turned}, {"edge_angles", {450, 450, 450, 450}}}), "validate").code == 0);
  CHECK(run_job_json(dir, keyed({{"frame", 3}, {"cage", turned}, {"edge_angles", {-270, -270, -270, -270}}}), "validate").code == 0);
  // keyed anchors
  check_refused(dir, keyed({{"frame", 3}, {"cage", kSquare}, {"anchor", {{"point", {150, 150}}}}}), "/keys/1/anchor/point");
  check_refused(dir, keyed({{"frame", 3}, {"cage", kSquare}, {"anchor", {{"scale", 0}}}}), "/keys/1/anchor/scale");
  json no_anchor = keyed({{"frame", 3}, {"cage", kSquare}, {"anchor", {{"target", {150, 150}}}}});
  no_anchor.erase("anchor");
  check_refused(dir, no_anchor, "/keys/1/anchor");
}
