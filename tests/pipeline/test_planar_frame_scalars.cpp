// `deform preview --colour-by abs-derivative` against a second computation: the per-vertex |f'| of a
// holomorphic method's written frame mesh (preview/planar_vertex_scalars.hpp over the rest
// triangulation the kind hands the preview, JobKind::preview_planar_rest) against |g'| of the
// method's exact derivative (PlanarMethod::derivative, what `deform export derivative` writes) at
// the interior vertices. The piecewise-linear map's Jacobian is g' up to O(h) per face; the error
// shrinks as the triangulation refines (measured: 1.8e-3 -> 1.0e-3 for Cauchy-Green, 3.0e-3 -> 1.6e-3
// for Szegő from density 4 to 2, first order; checked: below 1e-2 at density 4 and below 0.7 x that
// at density 2). The distortion of a holomorphic map tends to 1 likewise (5.4e-3 -> 3.0e-3, 8.7e-3 -> 4.8e-3).
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>

#include "mesh/mesh_io.hpp"
#include "pipeline/job_kinds.hpp"
#include "pipeline/pipeline_fixtures.hpp"
#include "pipeline/run_job.hpp"
#include "planar_job/planar_coordinates_stage.hpp"
#include "planar_job/planar_inputs.hpp"
#include "preview/planar_vertex_scalars.hpp"
#include "preview/vertex_scalars.hpp"
#include "stage_cache/stage_cache.hpp"

using namespace deform;
using nlohmann::json;
using namespace std::complex_literals;

namespace {

struct Errors {
  double abs_derivative = 0;  ///< max over interior vertices of | |f'| - |g'| | / |g'|
  double distortion = 0;      ///< max over interior vertices of distortion - 1
  long interior = 0;          ///< vertices compared
};

/// A planar job of `method` on the 100 x 100 square keyed to `moved` at frame 2, at `density`, run
/// for frame 2 in `dir`; its rest triangulation (as the preview gets it) and frame 2's mesh.
struct SquareFrame {
  Job job;
  PlanarPreviewRest rest;
  TriMesh frame;
};
SquareFrame run_square_frame(const deform_test::ScratchDir& dir, const std::string& method, double density, const json& moved) {
  const json square = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  const json j = {{"kind", "planar"}, {"cage", {{"points", square}}}, {"method", method}, {"density", density},
                  {"keys", {{{"frame", 1}, {"cage", square}}, {{"frame", 2}, {"cage", moved}}}},
                  {"output", {{"mesh", "out/p.####.obj"}}}};
  SquareFrame r{deform_test::write_and_load(dir, j), {}, {}};
  RunOptions o;
  o.cache_dir = (dir / "cache").string();
  o.frames = "2";
  REQUIRE(run_job(r.job, o).frames_failed == 0);
  StageCache cache(o.cache_dir);
  r.rest = job_kind(r.job).preview_planar_rest(r.job, cache);
  MeshReadOptions ro;
  ro.check = false;
  r.frame = read_mesh((dir / "out" / "p.0002.obj").string(), ro);
  REQUIRE(r.frame.F == r.rest.F);
  return r;
}

/// Run `method` on a 100 x 100 square whose corner (100, 100) moves to (125, 112) at frame 2, at
/// `density`, and compare frame 2's per-vertex scalars with the method's g' at the vertices at
/// least 15 px inside the square.
Errors frame_errors(const std::string& method, double density) {
  const deform_test::ScratchDir dir("planar_frame_scalars_" + method + std::to_string(static_cast<int>(10 * density)));
  const SquareFrame sq = run_square_frame(dir, method, density, json{{0, 0}, {100, 0}, {125, 112}, {0, 100}});
  const Job& job = sq.job;
  const PlanarPreviewRest& rest = sq.rest;
  const TriMesh& frame = sq.frame;
  StageCache cache((dir / "cache").string());
  const Eigen::VectorXd d = vertex_abs_derivative(rest.V, frame.V, frame.F);
  const Eigen::VectorXd k = vertex_conformal_distortion(rest.V, frame.V, frame.F);
  // The second computation: the method's own derivative at the rest points.
  PlanarInputs in = load_planar_inputs(job);
  const std::shared_ptr<PlanarCoordinates> st = planar_coordinates(job, in, cache);
  json summary;
  in.method->load(st->blob, summary);
  REQUIRE(in.method->offers_derivative());
  std::vector<Eigen::Index> inner;
  for (Eigen::Index v = 0; v < rest.V.rows(); ++v) {
    const double x = rest.V(v, 0), y = rest.V(v, 1);
    if (std::min({x, y, 100 - x, 100 - y}) >= 15) inner.push_back(v);
  }
  Eigen::VectorXcd points(static_cast<Eigen::Index>(inner.size()));
  for (size_t i = 0; i < inner.size(); ++i) points[i] = {rest.V(inner[i], 0), rest.V(inner[i], 1)};
  const Eigen::VectorXcd g = in.method->derivative(points, 2);
  Errors e;
  e.interior = static_cast<long>(inner.size());
  for (size_t i = 0; i < inner.size(); ++i) {
    e.abs_derivative = std::max(e.abs_derivative, std::abs(d[inner[i]] - std::abs(g[i])) / std::abs(g[i]));
    e.distortion = std::max(e.distortion, k[inner[i]] - 1.0);
  }
  return e;
}

}  // namespace

TEST_CASE("planar frame scalars: |f'| of a holomorphic frame converges to the method's |g'| as the triangulation refines") {
  for (const std::string method : {"cauchy-green", "szego"}) {
    const Errors coarse = frame_errors(method, 4.0), fine = frame_errors(method, 2.0);
    INFO(method << ": |f'| relative error " << coarse.abs_derivative << " (density 4, " << coarse.interior << " vertices), "
                << fine.abs_derivative << " (density 2, " << fine.interior << "); distortion - 1 " << coarse.distortion
                << ", " << fine.distortion);
    CHECK(coarse.interior > 200);
    CHECK(coarse.abs_derivative < 1e-2);
    CHECK(fine.abs_derivative < 0.7 * coarse.abs_derivative);
    CHECK(coarse.distortion < 5e-2);
    CHECK(fine.distortion < 0.7 * coarse.distortion);
  }
}

TEST_CASE("planar frame scalars: a similarity key gives |f'| = s, distortion 1 and edge ratio s over the rest triangulation") {
  // Cauchy-Green coordinates reproduce a similarity of the cage exactly (thesis 3.2): every rest
  // triangle is scaled by s = 1.5 and turned, so all three per-vertex figures are closed forms (to the
  // OBJ's printed digits).
  const deform_test::ScratchDir dir("planar_frame_scalars_similarity");
  const std::complex<double> a = std::polar(1.5, 0.4), b(20, -10);
  json moved = json::array();
  for (const std::complex<double> p : std::initializer_list<std::complex<double>>{0.0, 100.0, 100.0 + 100i, 100i}) {
    const std::complex<double> w = a * p + b;
    moved.push_back(json::array({w.real(), w.imag()}));
  }
  const SquareFrame sq = run_square_frame(dir, "cauchy-green", 5, moved);
  const PlanarPreviewRest& rest = sq.rest;
  const TriMesh& frame = sq.frame;
  const Eigen::VectorXd d = vertex_abs_derivative(rest.V, frame.V, frame.F);
  const Eigen::VectorXd k = vertex_conformal_distortion(rest.V, frame.V, frame.F);
  const Eigen::VectorXd e = vertex_edge_length_ratio(rest.V, frame.V, frame.F);
  REQUIRE(d.size() == rest.V.rows());
  CHECK((d.array() - 1.5).abs().maxCoeff() < 1e-4);
  CHECK((k.array() - 1.0).abs().maxCoeff() < 1e-4);
  CHECK((e.array() - 1.5).abs().maxCoeff() < 1e-4);
}
