#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "mesh/dmat_io.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;
using nlohmann::json;
using deform::read_file_bytes;
using deform::write_text_atomic;

namespace {
const std::string kData = DEFORM_DATA "/skinning";

std::string write_job(const fs::path& dir, const json& j, const std::string& name = "job.json") {
  const std::string path = (dir / name).string();
  write_text_atomic(path, j.dump(2));
  return path;
}
json hand_job() {
  return json{{"kind", "skeletal"},
              {"rest", kData + "/hand/rest.obj"},
              {"skeleton", kData + "/hand/skeleton.tgf"},
              {"handles", kData + "/hand/handles.dmat"},
              {"poses", {{"dmat", kData + "/hand/pose.dmat"}}},
              {"output", {{"mesh", "out/hand.####.obj"}, {"report", "out/report.json"}}}};
}
}  // namespace

TEST_CASE("deform --version, --help and bad usage") {
  const CliResult v = run_deform("--version");
  CHECK(v.code == 0);
  CHECK(has(v.out, "deform " DEFORM_VERSION));
  const CliResult h = run_deform("run --help");
  CHECK(h.code == 0);
  CHECK(has(h.out, "--skip-existing"));
  CHECK(run_deform("").code == 2);                 // no subcommand
  CHECK(run_deform("run").code == 2);              // no job
  CHECK(run_deform("run x.json --bogus").code == 2);
  CHECK(run_deform("--threads -3 validate x.json").code == 2);
}

TEST_CASE("a bad job is refused with the file, the JSON path and exit 2, writing nothing") {
  const ScratchDir dir("cli-bad-job");
  SECTION("missing job file") {
    const CliResult r = run_deform("validate " + (dir / "none.json").string());
    CHECK(r.code == 2);
    CHECK(has(r.out, "none.json: job file not found"));
  }
  SECTION("malformed JSON") {
    write_text_atomic((dir / "job.json").string(), "{\"kind\": ");
    const CliResult r = run_deform("run " + (dir / "job.json").string());
    CHECK(r.code == 2);
    CHECK(has(r.out, "job.json: malformed JSON"));
  }
  SECTION("unknown field") {
    json j = hand_job();
    j["output"]["meshes"] = "x.obj";
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/output/meshes: unknown field"));
  }
  SECTION("handle file of the wrong length") {
    json j = hand_job();
    j["handles"] = kData + "/cylinder/handles.dmat";
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "handles.dmat"));
  }
  SECTION("a pose with the wrong bone count") {
    json j = hand_job();
    j["poses"]["dmat"] = kData + "/context-aware/eg0.dmat";  // 28 bones, the hand has 20
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "eg0.dmat"));
  }
  SECTION("a zero quaternion") {
    Eigen::MatrixXd q = Eigen::MatrixXd::Zero(20, 4);
    q.col(3).setOnes();
    q.row(7).setZero();
    deform::write_dmat((dir / "zero.dmat").string(), q);
    json j = hand_job();
    j["poses"]["dmat"] = (dir / "zero.dmat").string();
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code != 0);
    CHECK(has(r.out, "zero.dmat"));
    CHECK_FALSE(fs::exists(dir / "out/hand.0001.obj"));
  }
  SECTION("a key naming a bone out of range") {
    json j = hand_job();
    j["poses"] = {{"keys", {{{"frame", 1}, {"bones", {{"25", {0, 0, 10}}}}}}}};
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/poses/keys/0: names bone 25; the skeleton has 20 bones"));
  }
  SECTION("a mesh part that no handle reaches") {
    // Two disjoint tetrahedra; the selectors catch only the first.
    write_text_atomic((dir / "two.obj").string(),
                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 5 0 1\n"
                      "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n");
    json j = {{"kind", "skeletal"},
              {"rest", "two.obj"},
              {"skeleton", {{"joints", {{{"position", {0, 0, 0}}}, {{"position", {1, 0, 0}}, {"parent", 0}}, {{"position", {2, 0, 0}}, {"parent", 1}}}}}},
              {"handles", {{{"bone", 0}, {"sphere", {{"center", {0, 0, 0}}, {"radius", 0.1}}}}, {{"bone", 1}, {"sphere", {{"center", {1, 0, 0}}, {"radius", 0.1}}}}}},
              {"poses", {{"keys", {{{"frame", 1}, {"bones", {{"1", {0, 0, 30}}}}}}}}},
              {"output", {{"mesh", "out/two.####.obj"}}}};
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "handle"));
    CHECK_FALSE(fs::exists(dir / "out/two.0001.obj"));
  }
}

TEST_CASE("bad planar input: self-intersecting cage, control outside, cage outside the image, empty image") {
  const ScratchDir dir("cli-bad-planar");
  const std::string img = deform_test::skimage_image("horse.png");
  json j = {{"kind", "planar"}, {"image", img}, {"cage", {{"points", {{10, 10}, {300, 10}, {300, 300}, {10, 300}}}}},
            {"keys", {{{"frame", 1}, {"cage", {{10, 10}, {300, 10}, {300, 300}, {10, 300}}}}}},
            {"output", {{"image", "out/h.####.exr"}}}};
  SECTION("valid, and a clockwise cage is accepted reoriented") {
    CHECK(run_deform("validate " + write_job(dir, j)).code == 0);
    j["cage"]["points"] = {{10, 10}, {10, 300}, {300, 300}, {300, 10}};
    j["keys"][0]["cage"] = j["cage"]["points"];
    const CliResult r = run_deform("validate " + write_job(dir, j));
    CHECK(r.code == 0);
    CHECK(has(r.out, "clockwise"));
  }
  SECTION("self-intersecting") {
    j["cage"]["points"] = {{10, 10}, {300, 300}, {300, 10}, {10, 300}};
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/cage/points"));
  }
  SECTION("cage outside the image") {
    j["cage"]["points"] = {{1000, 1000}, {1300, 1000}, {1300, 1300}};
    j["keys"][0]["cage"] = j["cage"]["points"];
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/cage: the cage lies outside the image"));
  }
  SECTION("control point outside the cage") {
    j["method"] = "mls";
    j["controls"] = {{50, 50}, {400, 50}};
    j["keys"] = {{{"frame", 1}, {"controls", j["controls"]}}};
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/controls/1: control point lies outside the cage"));
  }
  SECTION("a density that would need more memory than the machine has") {
    j["density"] = 0.001;
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/density: a 0.001 px triangulation of this cage has about"));
  }
  SECTION("an output frame beyond 16384 x 16384") {
    j["output"]["size"] = {65536, 65536};
    const CliResult r = run_deform("validate " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "/output/size: a frame of more than 16384 x 16384 pixels"));
  }
  SECTION("zero-sized image") {
    write_text_atomic((dir / "empty.png").string(), "");
    j["image"] = "empty.png";
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "empty.png"));
  }
  SECTION("NaN in a cage OBJ") {
    write_text_atomic((dir / "cage.obj").string(), "v 10 10 0\nv nan 10 0\nv 300 300 0\n");
    j["cage"] = {{"obj", "cage.obj"}};
    j["keys"][0]["cage"] = {{10, 10}, {300, 10}, {300, 300}};
    const CliResult r = run_deform("run " + write_job(dir, j));
    CHECK(r.code == 2);
    CHECK(has(r.out, "cage.obj"));
  }
  CHECK_FALSE(fs::exists(dir / "out/h.0001.exr"));
}

TEST_CASE("run --dry-run lists frames and outputs and writes nothing; progress lines for farms") {
  const ScratchDir dir("cli-dry-run");
  const std::string job = write_job(dir, hand_job());
  const CliResult d = run_deform("run " + job + " --frames 21-25x2,3 --dry-run");
  CHECK(d.code == 0);
  CHECK(has(d.out, "frame 21: " + (dir / "out/hand.0021.obj").string()));
  CHECK(has(d.out, "frame 3: "));
  CHECK_FALSE(has(d.out, "frame 22"));
  CHECK_FALSE(fs::exists(dir / "out"));
  const CliResult r = run_deform("run " + job + " --frames 1-4");
  CHECK(r.code == 0);
  CHECK(has(r.out, "ALF_PROGRESS 25%\n"));
  CHECK(has(r.out, "ALF_PROGRESS 100%\n"));
  CHECK_FALSE(has(r.out, "\r"));
  CHECK(has(r.out, "4 frames written"));
  const CliResult q = run_deform("-q run " + job + " --frames 1-4");
  CHECK(q.out.empty());
  // Frames beyond the pose sequence are refused up front, naming them: exit 2, nothing written.
  const CliResult beyond = run_deform("-q run " + job + " --frames 30-36");
  CHECK(beyond.code == 2);
  CHECK(has(beyond.out, "names 2 frames the job does not define (35-36); the job's frames are 1-34"));
  CHECK_FALSE(fs::exists(dir / "out/hand.0030.obj"));
  CHECK(run_deform("-q run " + job + " --frames 40-42").code == 2);
  CHECK(run_deform("-q run " + job + " --frames 1-3x0").code == 2);
}

TEST_CASE("stage commands share the cache; export writes weights as DMAT") {
  const ScratchDir dir("cli-stages");
  const std::string job = write_job(dir, hand_job());
  CHECK(run_deform("precompute " + job).code == 0);
  const CliResult s = run_deform("-v solve " + job + " --frames 2");
  CHECK(s.code == 0);
  CHECK(has(s.out, "cache hit"));
  CHECK(run_deform("export weights " + job + " -o " + (dir / "W.dmat").string()).code == 0);
  const Eigen::MatrixXd W = deform::read_dmat((dir / "W.dmat").string());
  CHECK(W.rows() == 4780);
  CHECK(W.cols() == 20);
  CHECK((W.rowwise().sum().array() - 1).abs().maxCoeff() < 1e-9);
  CHECK(run_deform("export anchors " + job + " -o x").code == 2);
}

TEST_CASE("non-unit quaternions are normalised with a warning; export coords writes an EXR per function") {
  const ScratchDir dir("cli-normalise");
  Eigen::MatrixXd q = deform::read_dmat(kData + "/hand/pose_target.dmat");
  q.row(3) *= 2.5;
  deform::write_dmat((dir / "scaled.dmat").string(), q);
  json j = hand_job();
  j["poses"] = {{"dmat", (dir / "scaled.dmat").string()}};
  const CliResult r = run_deform("run " + write_job(dir, j));
  CHECK(r.code == 0);
  CHECK(has(r.out, "normalised"));
  const std::string horse = (fs::path(DEFORM_SOURCE_DIR) / "configs/horse-szego.json").string();
  const std::string exr = (dir / "k3.exr").string();
  CHECK(run_deform("export coords " + horse + " --function 3 --resolution 64 -o " + exr).code == 0);
  CHECK(fs::file_size(exr) > 1000);
  CHECK(run_deform("export coords " + horse + " --function 999 -o " + exr).code == 2);
}

TEST_CASE("deform diff: exit 0 for equal outputs, 1 between the thresholds, 2 over them, 4 for unreadable input") {
  const ScratchDir dir("cli-diff");
  write_text_atomic((dir / "a.obj").string(), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text_atomic((dir / "b.obj").string(), "v 0 0 0\nv 1 0 0\nv 0 1 0.25\nf 1 2 3\n");
  CHECK(run_deform("diff " + (dir / "a.obj").string() + " " + (dir / "a.obj").string()).code == 0);
  const CliResult r = run_deform("diff --json " + (dir / "a.obj").string() + " " + (dir / "b.obj").string());
  CHECK(r.code == 2);
  const json j = json::parse(r.out);
  CHECK(j.dump().find("0.25") != std::string::npos);
  CHECK(run_deform("diff --fail 0.3 --warn 0.1 " + (dir / "a.obj").string() + " " + (dir / "b.obj").string()).code == 1);
  CHECK(run_deform("diff " + (dir / "a.obj").string() + " " + (dir / "nope.obj").string()).code == 4);
}
