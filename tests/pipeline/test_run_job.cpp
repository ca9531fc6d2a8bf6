#include <catch2/catch.hpp>

#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mesh/mesh_io.hpp"
#include "pipeline/run_job.hpp"
#include "pipeline/pipeline_fixtures.hpp"
#include "support/test_data.hpp"

using namespace deform;
using nlohmann::json;
namespace fs = std::filesystem;
using deform_test::ScratchDir;
using deform_test::kCyl;
using deform_test::write_and_load;

namespace {
json cylinder_job(const std::string& method, const json& keys) {
  return json{{"kind", "skeletal"},
              {"rest", kCyl + "/rest.obj"},
              {"skeleton", kCyl + "/skeleton.tgf"},
              {"handles", kCyl + "/handles.dmat"},
              {"poses", {{"keys", keys}}},
              {"method", method},
              {"root", 1},
              {"output", {{"mesh", "out/cyl.####.obj"}, {"report", "out/report.json"}}}};
}

// A clockwise (as listed) L-shaped cage and a similarity of it as the target.
const std::vector<std::complex<double>> kCage = {{10, 10}, {10, 90}, {40, 90}, {40, 40}, {90, 40}, {90, 10}};
const std::complex<double> kA(0.8, 0.35), kB(12.5, -4.0);  // z -> a z + b

json planar_job(const std::string& method) {
  json cage = json::array(), target = json::array();
  for (auto z : kCage) {
    cage.push_back({z.real(), z.imag()});
    const auto w = kA * z + kB;
    target.push_back({w.real(), w.imag()});
  }
  json j = {{"kind", "planar"}, {"method", method}, {"cage", {{"points", cage}}}, {"density", 6.0},
            {"output", {{"mesh", "out/p.####.obj"}}}};
  if (method == "p2p" || method == "mls") {
    json c = json::array(), t = json::array();
    for (std::complex<double> z : {std::complex<double>(20, 20), {25, 75}, {75, 25}, {30, 30}, {20, 50}}) {
      c.push_back({z.real(), z.imag()});
      const auto w = kA * z + kB;
      t.push_back({w.real(), w.imag()});
    }
    j["controls"] = c;
    if (method == "p2p") j["lambda"] = 1e-4;  // a field of p2p alone: refused as unknown for mls
    j["keys"] = {{{"frame", 1}, {"controls", c}}, {{"frame", 3}, {"controls", t}}};
  } else {
    j["keys"] = {{{"frame", 1}, {"cage", cage}}, {{"frame", 3}, {"cage", target}}};
  }
  return j;
}
}  // namespace

TEST_CASE("the identity pose returns the rest mesh for poisson, lbs and dqs") {
  const TriMesh rest = read_mesh(kCyl + "/rest.obj");
  const double diag = (rest.V.colwise().maxCoeff() - rest.V.colwise().minCoeff()).norm();
  for (const char* method : {"poisson", "lbs", "dqs"}) {
    INFO(method);
    const ScratchDir dir(std::string("identity-") + method);
    const Job job = write_and_load(dir, cylinder_job(method, {{{"frame", 1}, {"bones", {{"0", {0, 0, 0}}}}}}));
    const RunSummary s = run_job(job, {});
    REQUIRE(s.frames_written == 1);
    const TriMesh out = read_mesh((dir / "out/cyl.0001.obj").string());
    REQUIRE(out.V.rows() == rest.V.rows());
    CHECK(out.F == rest.F);
    CHECK((out.V - rest.V).cwiseAbs().maxCoeff() <= 1e-12 * diag);
  }
}

TEST_CASE("a planar target cage that is a similarity of the source maps every point by it") {
  for (const char* method : {"cauchy-green", "szego", "p2p", "mls"}) {
    INFO(method);
    const ScratchDir dir(std::string("similarity-") + method);
    const Job job = write_and_load(dir, planar_job(method));
    REQUIRE(run_job(job, {}).frames_written == 3);
    const TriMesh src = read_mesh((dir / "out/p.0001.obj").string());
    const TriMesh dst = read_mesh((dir / "out/p.0003.obj").string());
    REQUIRE(src.V.rows() == dst.V.rows());
    double worst = 0;
    for (Eigen::Index i = 0; i < src.V.rows(); ++i) {
      const std::complex<double> z(src.V(i, 0), src.V(i, 1)), w(dst.V(i, 0), dst.V(i, 1));
      worst = std::max(worst, std::abs(w - (kA * z + kB)));
    }
    CHECK(worst <= 1e-10 * 100);  // relative to the cage size (100 px)
  }
}

TEST_CASE("outputs are byte-identical for any thread count; the cache and --skip-existing are used") {
  const ScratchDir dir("determinism");
  json j = cylinder_job("poisson", {{{"frame", 1}, {"bones", {{"0", {0, 0, 0}}}}},
                                    {{"frame", 4}, {"bones", {{"0", {0, 0, 270}}}}}});
  const Job job = write_and_load(dir, j);
  set_thread_count(1);
  RunSummary s1 = run_job(job, {});
  CHECK(s1.cache.misses == 2);  // the fields and the Poisson factor
  std::vector<std::string> first;
  for (int f = 1; f <= 4; ++f) first.push_back(read_file_bytes((dir / ("out/cyl.000" + std::to_string(f) + ".obj")).string()));
  set_thread_count(2);
  RunSummary s2 = run_job(job, {});
  CHECK(s2.cache.hits == 2);  // the fields and the factor come from the first run's cache
  for (int f = 1; f <= 4; ++f)
    CHECK(read_file_bytes((dir / ("out/cyl.000" + std::to_string(f) + ".obj")).string()) == first[static_cast<size_t>(f - 1)]);
  RunOptions skip;
  skip.skip_existing = true;
  fs::remove(dir / "out/cyl.0003.obj");
  const RunSummary s3 = run_job(job, skip);
  CHECK(s3.frames_skipped == 3);
  CHECK(s3.frames_written == 1);
  CHECK(read_file_bytes((dir / "out/cyl.0003.obj").string()) == first[2]);
  set_thread_count(0);
}

TEST_CASE("frames that fail are counted and reported while the others are written (exit 3)") {
  const ScratchDir dir("frame-failure");
  json j = cylinder_job("lbs", nullptr);
  j["poses"] = {{"dmat", kCyl + "/pose_target.dmat"}, {"ramp", 3}};  // frames 1-3
  const Job job = write_and_load(dir, j);
  // Frames the job does not define are refused before anything runs.
  RunOptions beyond;
  beyond.frames = "1-5";
  CHECK_THROWS_AS(run_job(job, beyond), Error);
  CHECK_FALSE(fs::exists(dir / "out"));
  // A file where frame 2's folder goes: that frame fails alone. (A folder at a frame's own path is
  // refused before the first frame: test_output_paths.cpp.)
  j["output"]["mesh"] = "out/f####/cyl.obj";
  const Job per_folder = write_and_load(dir, j);
  fs::create_directories(dir / "out");
  write_text_atomic((dir / "out/f0002").string(), "not a folder\n");
  const RunSummary s = run_job(per_folder, {});
  CHECK(s.frames_written == 2);
  CHECK(s.frames_failed == 1);
  CHECK(s.exit_code() == kExitFramesFailed);
  CHECK(fs::exists(dir / "out/f0001/cyl.obj"));
  CHECK(fs::exists(dir / "out/f0003/cyl.obj"));
  const json report = json::parse(read_file_bytes((dir / "out/report.json").string()));
  REQUIRE(report["frames"].size() == 3);
  CHECK(report["frames"][1]["error"].get<std::string>().find("cannot create folder") != std::string::npos);
}

TEST_CASE("a .ply output pattern writes binary PLY frames that read back exactly") {
  const ScratchDir dir("ply-output");
  json j = cylinder_job("lbs", {{{"frame", 1}, {"bones", {{"0", {0, 0, 30}}}}}});
  j["output"]["mesh"] = "out/cyl.####.ply";
  REQUIRE(run_job(write_and_load(dir, j), {}).frames_written == 1);
  j["output"]["mesh"] = "out/cyl.####.obj";
  REQUIRE(run_job(write_and_load(dir, j), {}).frames_written == 1);
  const TriMesh ply = read_mesh((dir / "out/cyl.0001.ply").string());
  const TriMesh obj = read_mesh((dir / "out/cyl.0001.obj").string());
  CHECK(ply.F == obj.F);
  CHECK(ply.V == obj.V);  // both round-trip doubles exactly
}

TEST_CASE("single-precision coordinate storage stays within a thousandth of a pixel of double") {
  std::map<std::string, TriMesh> out;
  for (const char* precision : {"double", "float"}) {
    const ScratchDir dir(std::string("precision-") + precision);
    json j = planar_job("szego");
    j["precision"] = precision;
    // a non-similar target: move one vertex of the L
    j["keys"][1]["cage"][3] = {47.0, 33.0};
    REQUIRE(run_job(write_and_load(dir, j), {}).frames_written == 3);
    out[precision] = read_mesh((dir / "out/p.0003.obj").string());
  }
  REQUIRE(out["float"].V.rows() == out["double"].V.rows());
  const double err = (out["float"].V - out["double"].V).cwiseAbs().maxCoeff();
  WARN("float vs double storage, max difference " << err << " px on a 100 px cage");
  CHECK(err < 1e-3);
  CHECK(err > 0);  // float storage really is in use
}

TEST_CASE("warped EXR frames are byte-identical for any thread count and across runs") {
  const ScratchDir dir("exr-determinism");
  json j = planar_job("szego");
  j["image"] = deform_test::skimage_image("astronaut.png");
  j["keys"][1]["cage"][3] = {47.0, 33.0};
  j["output"]["image"] = "out/p.####.exr";
  j["output"]["size"] = {160, 120};
  const Job job = write_and_load(dir, j);
  std::vector<std::string> first;
  for (int threads : {1, 2, 3}) {
    set_thread_count(threads);
    REQUIRE(run_job(job, {}).frames_written == 3);
    for (int f = 1; f <= 3; ++f) {
      const std::string bytes = read_file_bytes((dir / ("out/p.000" + std::to_string(f) + ".exr")).string());
      if (threads == 1) first.push_back(bytes);
      else CHECK(bytes == first[static_cast<size_t>(f - 1)]);
    }
  }
  set_thread_count(0);
  CHECK(first[2] != first[0]);  // the frames differ: the test compares real warps
}

TEST_CASE("a user's 2D mesh is mapped vertex by vertex, keeping its vertices and faces") {
  const ScratchDir dir("user-mesh");
  // A fan of triangles inside the L-shaped cage, some vertices on its boundary.
  write_text_atomic((dir / "shape.obj").string(),
                    "v 10 10 0\nv 40 10 0\nv 40 40 0\nv 10 40 0\nv 25 25 0\nv 20 80 0\nv 80 20 0\n"
                    "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 4 3 6\nf 2 7 3\n");
  json j = planar_job("cauchy-green");
  j["mesh"] = "shape.obj";
  REQUIRE(run_job(write_and_load(dir, j), {}).frames_written == 3);
  const TriMesh in = read_mesh((dir / "shape.obj").string());
  const TriMesh out = read_mesh((dir / "out/p.0003.obj").string());
  REQUIRE(out.V.rows() == in.V.rows());
  CHECK(out.F == in.F);
  for (Eigen::Index i = 0; i < in.V.rows(); ++i) {
    const std::complex<double> z(in.V(i, 0), in.V(i, 1)), w(out.V(i, 0), out.V(i, 1));
    CHECK(std::abs(w - (kA * z + kB)) < 1e-10 * 100);
  }
  // A vertex outside the cage is refused, naming it.
  write_text_atomic((dir / "shape.obj").string(), "v 10 10 0\nv 95 95 0\nv 10 40 0\nf 1 2 3\n");
  CHECK_THROWS_WITH(run_job(write_and_load(dir, j), {}), Catch::Contains("vertex 1 lies outside the cage"));
}

TEST_CASE("translation and scale keys: a root translation and a uniform 2x scale are reproduced by every method") {
  const TriMesh rest = read_mesh(kCyl + "/rest.obj");
  const double diag = (rest.V.colwise().maxCoeff() - rest.V.colwise().minCoeff()).norm();
  const Eigen::RowVector3d t1(0.5, -1, 2), t3(-3, 0.25, 1);
  // Both bones of the cylinder leave joint 0 at the origin: both are roots.
  const json keys = {{{"frame", 1}, {"translations", {{0.5, -1, 2}, {0.5, -1, 2}}}},
                     {{"frame", 3}, {"translations", {{"0", {-3, 0.25, 1}}, {"1", {-3, 0.25, 1}}}}, {"scales", {2, {2, 2, 2}}}}};
  for (const char* method : {"poisson", "lbs", "dqs"}) {
    INFO(method);
    const ScratchDir dir(std::string("trs-keys-") + method);
    json j = cylinder_job(method, keys);
    j["interpolation"] = "step";
    const RunSummary s = run_job(write_and_load(dir, j), {});
    REQUIRE(s.frames_written == 3);
    const Eigen::MatrixXd X1 = read_mesh((dir / "out/cyl.0001.obj").string()).V;
    const Eigen::MatrixXd X2 = read_mesh((dir / "out/cyl.0002.obj").string()).V;
    const Eigen::MatrixXd X3 = read_mesh((dir / "out/cyl.0003.obj").string()).V;
    const double tol = std::string(method) == "poisson" ? 1e-9 * diag : 1e-12 * diag;
    CHECK((X1 - (rest.V.rowwise() + t1)).cwiseAbs().maxCoeff() <= tol);
    CHECK(X2 == X1);  // step: frame 2 holds key 1
    CHECK((X3 - ((2.0 * rest.V).rowwise() + t3)).cwiseAbs().maxCoeff() <= tol);
  }
}

TEST_CASE("a key scale that is not positive is refused at its JSON path (exit 2)") {
  const ScratchDir dir("trs-bad-scale");
  const json keys = {{{"frame", 1}}, {{"frame", 3}, {"scales", {1, -2}}}};
  try {
    write_and_load(dir, cylinder_job("lbs", keys));
    FAIL("a negative scale was accepted");
  } catch (const JobError& e) {
    CHECK(e.exit_code() == kExitBadJob);
    CHECK(std::string(e.what()).find("/poses/keys/1/scales/1") != std::string::npos);
  }
  // A bone the skeleton does not have, named by a translation: refused when the inputs load.
  const json far = {{{"frame", 1}, {"translations", {{"7", {0, 0, 1}}}}}};
  CHECK_THROWS_WITH(run_job(write_and_load(dir, cylinder_job("lbs", far)), {}),
                    Catch::Contains("/poses/keys/0/translations: names bone 7; the skeleton has 2 bones"));
}
