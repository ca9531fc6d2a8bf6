// Rig jobs (`"rig"`, issue 16) through the deform executable on Debian's assimp-testmodels: lbs with
// the asset's weights reproduces lib/rig's LBS of the file (checked against assimp in tests/rig), a
// multi-mesh character runs with its parts attached, and the bad inputs of issue 16 exit 2 with
// nothing written. Each test skips, saying so, when assimp-testmodels is not installed.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::fresh_dir;
using deform_test::has;
using deform_test::run_deform;
using nlohmann::json;

namespace {

const std::string kModels = "/usr/share/assimp/models/";

#define MODEL_OR_SKIP(rel)                                                                    \
  if (!fs::is_regular_file(kModels + rel)) {                                                  \
    WARN("SKIPPED: " << kModels << rel << " missing (Debian package assimp-testmodels)");   \
    return;                                                                                   \
  }

json rig_job(const std::string& rig, const std::string& method = "lbs") {
  return json{{"kind", "skeletal"}, {"rig", rig}, {"method", method}, {"weights", "asset"},
              {"output", {{"mesh", "out/m.####.obj"}, {"report", "out/report.json"}}}};
}

std::string write_job(const fs::path& dir, const json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(2));
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Run `job` and require exit 2, each of `parts` in the message, and no output folder.
void refused(const fs::path& dir, const json& job, const std::vector<std::string>& parts) {
  const auto r = run_deform("run " + write_job(dir, job));
  INFO(r.out);
  CHECK(r.code == 2);
  for (const auto& p : parts) CHECK(has(r.out, p));
  CHECK(!fs::exists(dir / "out" / "m.0001.obj"));
}

}  // namespace

TEST_CASE("rig jobs: an FBX character runs with lbs and asset weights, frames from the file's 24 fps") {
  MODEL_OR_SKIP("FBX/animation_with_skeleton.fbx");
  const fs::path dir = fresh_dir("rig-fbx-lbs");
  json job = rig_job(kModels + "FBX/animation_with_skeleton.fbx");
  job["frames"] = "1,11,21";
  const auto r = run_deform("run " + write_job(dir, job));
  INFO(r.out);
  REQUIRE(r.code == 0);
  CHECK(fs::exists(dir / "out" / "m.0021.obj"));
  CHECK(!fs::exists(dir / "out" / "m.0022.obj"));
  const json rep = json::parse(slurp((dir / "out" / "report.json").string()));
  INFO(rep.dump(1).substr(0, 2000));
  CHECK(rep.dump().find("\"fps\":24") != std::string::npos);
}

TEST_CASE("export rest writes a rig's bind-pose mesh: the vertices and faces every frame has") {
  MODEL_OR_SKIP("FBX/huesitos.fbx");
  const fs::path dir = fresh_dir("rig-export-rest");
  json job = rig_job(kModels + "FBX/huesitos.fbx");
  job["frames"] = "1";
  const std::string file = write_job(dir, job);
  const auto e = run_deform("export rest " + file + " -o " + (dir / "rest.obj").string());
  INFO(e.out);
  REQUIRE(e.code == 0);
  REQUIRE(run_deform("-q run " + file).code == 0);
  const auto count = [](const std::string& text, const char* prefix) {
    size_t n = 0;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
    return n;
  };
  const std::string rest = slurp((dir / "rest.obj").string()), frame = slurp((dir / "out" / "m.0001.obj").string());
  CHECK(count(rest, "v ") > 0);
  CHECK(count(rest, "v ") == count(frame, "v "));
  CHECK(count(rest, "f ") == count(frame, "f "));
  // A planar job has no rest mesh to export: refused naming what it exports.
  const auto p = run_deform("export rest " + std::string(DEFORM_SOURCE_DIR) + "/configs/horse-cauchy-green.json -o " +
                            (dir / "x.obj").string());
  CHECK(p.code == 2);
  CHECK(!fs::exists(dir / "x.obj"));
}

TEST_CASE("rig jobs: the .glb carries the rig's texture coordinates, a render vertex per UV seam side; export gltf writes the same bytes") {
  MODEL_OR_SKIP("FBX/animation_with_skeleton.fbx");
  const fs::path dir = fresh_dir("rig-glb-uv");
  json job = rig_job(kModels + "FBX/animation_with_skeleton.fbx");
  job["frames"] = "1,11,21";
  job["output"]["gltf"] = "out/seq.glb";
  const std::string file = write_job(dir, job);
  const auto r = run_deform("-q run " + file);
  INFO(r.out);
  REQUIRE(r.code == 0);
  const std::string glb = slurp((dir / "out" / "seq.glb").string());
  REQUIRE(glb.size() > 20);
  uint32_t json_len = 0;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const json g = json::parse(glb.substr(20, json_len));
  const json& attr = g["meshes"][0]["primitives"][0]["attributes"];
  REQUIRE(attr.contains("TEXCOORD_0"));
  const long rendered = g["accessors"][attr["POSITION"].get<int>()]["count"].get<long>();
  const long uvs = g["accessors"][attr["TEXCOORD_0"].get<int>()]["count"].get<long>();
  CHECK(uvs == rendered);
  size_t welded = 0, faces = 0;
  std::istringstream obj(slurp((dir / "out" / "m.0001.obj").string()));
  for (std::string line; std::getline(obj, line);) welded += line.rfind("v ", 0) == 0, faces += line.rfind("f ", 0) == 0;
  CHECK(rendered > static_cast<long>(welded));  // the character has UV seams
  CHECK(rendered <= 3 * static_cast<long>(faces));
  const auto e = run_deform("-q export gltf " + file + " -o " + (dir / "again.glb").string());
  INFO(e.out);
  REQUIRE(e.code == 0);
  CHECK(slurp((dir / "again.glb").string()) == glb);
}

TEST_CASE("rig jobs: BCN_Epileptic.X's three meshes run with lbs, dqs and poisson, every part placed") {
  MODEL_OR_SKIP("X/BCN_Epileptic.X");
  // poisson: the parts without a root-handle vertex are pinned by their own bones (stitch_pins), not
  // refused; every frame's report entry carries its quality figures.
  for (const char* method : {"lbs", "dqs", "poisson"}) {
    const fs::path dir = fresh_dir(std::string("rig-bcn-") + method);
    json job = rig_job(kModels + "X/BCN_Epileptic.X", method);
    job["frames"] = "1,40";
    const auto r = run_deform("run " + write_job(dir, job));
    INFO(r.out);
    REQUIRE(r.code == 0);
    CHECK(fs::exists(dir / "out" / "m.0040.obj"));
    CHECK(slurp((dir / "out" / "m.0040.obj").string()).find("nan") == std::string::npos);
    const json rep = json::parse(slurp((dir / "out" / "report.json").string()));
    for (const json& f : rep["frames"]) {
      INFO(f.dump());
      CHECK(f["quality"]["min_edge_ratio"].get<double>() > 0);
      CHECK(f["quality"].contains("inverted_faces"));
    }
    if (std::string(method) == "poisson") CHECK(rep["precompute"]["part_pinned_components"].get<int>() >= 1);
  }
}

TEST_CASE("rig jobs: bad rig inputs exit 2 naming the file and what exists, nothing written") {
  MODEL_OR_SKIP("X/anim_test.x");
  const fs::path dir = fresh_dir("rig-bad");
  {  // a file assimp cannot read
    const std::string bad = (dir / "broken.fbx").string();
    deform::write_text_atomic(bad, "this is not a rig\n");
    refused(dir, rig_job(bad), {"broken.fbx", "assimp cannot read it"});
  }
  {  // no skinned mesh
    const std::string box = kModels + "OBJ/box.obj";
    if (fs::is_regular_file(box)) refused(dir, rig_job(box), {"box.obj", "no skinned mesh"});
  }
  {  // unknown animation, unknown mesh: the message lists those that exist
    json job = rig_job(kModels + "X/anim_test.x");
    job["animation"] = "walk";
    refused(dir, job, {"anim_test.x", "no animation 'walk'", "'cylinder_test'"});
    job.erase("animation");
    job["rig_mesh"] = "Tail";
    refused(dir, job, {"no mesh named 'Tail'", "'pCylinder1'"});
  }
  const std::string text = slurp(kModels + "X/anim_test.x");
  {  // NaN in a channel
    std::string t = text;
    const std::string key = "1;4;-1.000000,0.000000,0.000000,0.000000;;";
    const size_t at = t.find(key);
    REQUIRE(at != std::string::npos);
    t.replace(at, key.size(), "1;4;nan,0.000000,0.000000,0.000000;;");
    const std::string nan_rig = (dir / "nan.x").string();
    deform::write_text_atomic(nan_rig, t);
    refused(dir, rig_job(nan_rig), {"nan.x", "not finite"});
  }
  {  // more than 1e6 frames at the job's rate
    std::string t = text;
    const std::string key = "24;4;";  // the last key of a channel, at tick 24, moved to tick 1e8 - 1
    const size_t at = t.find(key);
    REQUIRE(at != std::string::npos);
    t.replace(at, key.size(), "99999999;4;");
    const std::string long_rig = (dir / "long.x").string();
    deform::write_text_atomic(long_rig, t);
    refused(dir, rig_job(long_rig), {"long.x", "more than the 1e6"});
  }
  {  // rest next to rig
    json job = rig_job(kModels + "X/anim_test.x");
    job["rest"] = "x.obj";
    refused(dir, job, {"/rest", "from \"rig\""});
  }
}

TEST_CASE("rig jobs: a bone without weights is reported, not refused") {
  MODEL_OR_SKIP("FBX/huesitos.fbx");
  const fs::path dir = fresh_dir("rig-unweighted");
  json job = rig_job(kModels + "FBX/huesitos.fbx");
  job["frames"] = "1";
  const auto r = run_deform("run " + write_job(dir, job));
  INFO(r.out);
  REQUIRE(r.code == 0);
  const std::string rep = slurp((dir / "out" / "report.json").string());
  CHECK(rep.find("unweighted_bones") != std::string::npos);
}
