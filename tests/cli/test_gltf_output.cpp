// output.gltf and `deform export gltf` (issue 16): the run's .glb and the one assembled from the
// written OBJ frames are the same bytes (OBJ round-trips doubles exactly), for a skeletal and a
// textured planar job; a resumed run writes it; refusals name the field. OBJ normals: on by default,
// off with output.normals false, and the v/f geometry unchanged either way.
#include <catch2/catch.hpp>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "mesh/mesh_io.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using namespace deform_test;
using nlohmann::json;

namespace {

/// A copy of `config` writing DIR/frame.####.obj and `extra` output fields; @return the job file
std::string config_job(const std::string& config, const fs::path& dir, const json& extra) {
  json output = {{"mesh", "x.obj"}};
  output.update(extra);
  return write_config_copy(relocated_config(kConfigsDir / (config + ".json")), output, dir, "frame", false);
}

std::string bytes(const fs::path& p) { return deform::read_file_bytes(p.string()); }

}  // namespace

TEST_CASE("gltf: the run's .glb equals the one export gltf assembles from the OBJ frames (skeletal, planar)") {
  for (const std::string config : {"cylinder-twist-lbs", "horse-cauchy-green"}) {
    const fs::path dir = fresh_dir("cli-gltf-" + config);
    const std::string job = config_job(config, dir, {{"gltf", (dir / "run.glb").string()}});
    const std::string cache = " --cache '" + (dir / "cache").string() + "'";
    const CliResult r = run_deform("-q run '" + job + "' --frames 1-9x4" + cache);
    INFO(r.out);
    REQUIRE(r.code == 0);
    const CliResult e = run_deform("-q export gltf '" + job + "' --frames 1-9x4 -o '" + (dir / "export.glb").string() + "'" + cache);
    INFO(e.out);
    REQUIRE(e.code == 0);
    CHECK(bytes(dir / "run.glb") == bytes(dir / "export.glb"));
    // Resumed: every frame skipped, the missing .glb still written, the same bytes.
    fs::remove(dir / "run.glb");
    REQUIRE(run_deform("-q run '" + job + "' --frames 1-9x4 --skip-existing" + cache).code == 0);
    CHECK(bytes(dir / "run.glb") == bytes(dir / "export.glb"));
    // A missing frame mesh: exit 2 naming the file.
    const CliResult miss = run_deform("-q export gltf '" + job + "' --frames 1-10 -o '" + (dir / "x.glb").string() + "'" + cache);
    CHECK(miss.code == 2);
    CHECK(has(miss.out, "frame.0002.obj"));
    CHECK(!fs::exists(dir / "x.glb"));
  }
}

TEST_CASE("gltf: refusals name the field: not .glb, no mesh output, an input as the target") {
  const fs::path dir = fresh_dir("cli-gltf-refusals");
  const std::string bad_ext = config_job("cylinder-twist-lbs", dir, {{"gltf", "seq.gltf"}});
  CliResult r = run_deform("validate '" + bad_ext + "'");
  CHECK(r.code == 2);
  CHECK(has(r.out, "/output/gltf"));
  json j = read_json(bad_ext);
  j["output"] = {{"image", (dir / "i.####.exr").string()}, {"gltf", (dir / "s.glb").string()}};
  j["kind"] = "planar";
  deform::write_text_atomic((dir / "nomesh.json").string(), j.dump());
  r = run_deform("validate '" + (dir / "nomesh.json").string() + "'");
  CHECK(r.code == 2);
  CHECK(has(r.out, "/output/gltf"));
  const std::string onto_job = config_job("cylinder-twist-lbs", dir, {{"gltf", (dir / "frame-job.json").string()}});
  r = run_deform("-q run '" + onto_job + "' --frames 1 --dry-run");
  CHECK(r.code == 2);
  j = read_json(bad_ext);
  j["fps"] = 0;
  deform::write_text_atomic((dir / "fps.json").string(), j.dump());
  r = run_deform("validate '" + (dir / "fps.json").string() + "'");
  CHECK(r.code == 2);
  CHECK(has(r.out, "/fps"));
}

TEST_CASE("OBJ normals: vn per vertex by default, none with output.normals false, v and f geometry the same") {
  const fs::path dir = fresh_dir("cli-obj-normals");
  const std::string with = config_job("cylinder-twist-lbs", dir / "with", json::object());
  const std::string without = config_job("cylinder-twist-lbs", dir / "without", {{"normals", false}});
  REQUIRE(run_deform("-q run '" + with + "' --frames 25 --cache '" + (dir / "c").string() + "'").code == 0);
  REQUIRE(run_deform("-q run '" + without + "' --frames 25 --cache '" + (dir / "c").string() + "'").code == 0);
  const std::string a = bytes(dir / "with" / "frame.0025.obj"), b = bytes(dir / "without" / "frame.0025.obj");
  CHECK(has(a, "\nvn "));
  CHECK(has(a, "//"));
  CHECK(!has(b, "vn "));
  const deform::TriMesh ma = deform::read_mesh((dir / "with" / "frame.0025.obj").string());
  const deform::TriMesh mb = deform::read_mesh((dir / "without" / "frame.0025.obj").string());
  CHECK(ma.V == mb.V);
  CHECK(ma.F == mb.F);
}
