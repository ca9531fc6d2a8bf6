// Blender as the oracle of armature deformation (issue 16, "Must show"): Blender imports the Debian
// rigs (assimp-testmodels), evaluates their armatures at 6 frames spread over the animation
// (rig_frames.py, timed inside Blender), and compare_rig.py measures deform's frames against it after
// a fitted similarity. The harness itself is checked on a synthetic "deform side" made from Blender's
// own dump (known similarity, permuted and duplicated vertices); the job with `rig`, `method: lbs`,
// `weights: asset` is written and run once deform accepts the `rig` field (skipped, saying so, until then).
#include <catch2/catch.hpp>

#include <cmath>
#include <Eigen/Core>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "blender/blender_run.hpp"
#include "core/atomic_file.hpp"
#include "support/configs.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using namespace deform_test;
using nlohmann::json;

namespace {

const char* const kRigs[] = {"FBX/animation_with_skeleton.fbx", "FBX/huesitos.fbx", "glTF2/simple_skin/simple_skin.gltf"};
const fs::path kModels = "/usr/share/assimp/models";

/// Blender's dump of `rig` (rig_frames.py, 6 frames) into DIR/blender.json, or null after printing
/// why it is skipped. Blender runs once per rig and test run; later calls copy its dump.
json blender_dump(const std::string& rig, const fs::path& dir) {
  static std::map<std::string, json> done;
  if (done.count(rig)) {
    std::ofstream(dir / "blender.json") << done[rig].dump();
    return done[rig];
  }
  if (!fs::exists(kModels / rig)) {
    print_skip("rig " + rig, (kModels / rig).string() + " is missing: install Debian's assimp-testmodels");
    return nullptr;
  }
  const std::string why = blender_unavailable();
  if (!why.empty()) {
    print_skip("rig " + rig, why);
    return nullptr;
  }
  const fs::path out = dir / "blender.json";
  // glTF at its keyframes: between them Blender's importer nlerps quaternions where glTF slerps
  // (rig_frames.py); FBX at frames spread evenly (Blender and assimp both give the file's curves).
  const bool at_keys = fs::path(rig).extension() == ".gltf" || fs::path(rig).extension() == ".glb";
  const CliResult r = run_blender_script("rig_frames.py", "'" + (kModels / rig).string() + "' '" + out.string() + "' 6" +
                                                              (at_keys ? " keys" : ""));
  INFO(r.out);
  REQUIRE(r.code == 0);
  for (size_t at = r.out.find("BLENDER_EVAL_MS"); at != std::string::npos; at = r.out.find("BLENDER_EVAL_MS", at + 1))
    std::printf("%s\n", r.out.substr(at, r.out.find('\n', at) - at).c_str());
  return done[rig] = read_json(out);
}

void write_obj(const fs::path& p, const std::vector<Eigen::Vector3d>& v) {
  std::string s;
  char line[128];
  for (const auto& x : v) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", x[0], x[1], x[2]);
    s += line;
  }
  deform::write_text_atomic(p.string(), s);
}

/// python3 with numpy (Debian's; a pyenv shim first on PATH may lack it).
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

json compare(const fs::path& dir, const std::string& args) {
  const CliResult r = run_shell(python() + " '" + (kBlenderScripts / "compare_rig.py").string() + "' '" +
                                (dir / "blender.json").string() + "' " + args + " --json '" + (dir / "cmp.json").string() + "'");
  INFO(r.out);
  REQUIRE(r.code == 0);
  std::printf("%s", r.out.c_str());
  return read_json(dir / "cmp.json");
}

}  // namespace

TEST_CASE("rig harness: Blender's armature frames of the Debian rigs; compare_rig recovers a known similarity") {
  for (const std::string rig : kRigs) {
    const fs::path dir = fresh_dir("blender-rig-harness-" + fs::path(rig).stem().string());
    const json b = blender_dump(rig, dir);
    if (b.is_null()) continue;
    REQUIRE(b["frames"].size() >= 5);
    // The animation moves the mesh (a harness comparing still frames would prove nothing).
    double moved = 0;
    for (const auto& fr : b["frames"])
      for (size_t i = 0; i < fr["positions"].size(); ++i)
        for (int k = 0; k < 3; ++k)
          moved = std::max(moved, std::abs(fr["positions"][i][k].get<double>() - b["frames"][0]["positions"][i][k].get<double>()));
    CHECK(moved > 0);
    // The deform side made from Blender's: y = s R x + t undone (Z-up -> Y-up, centimetres), vertices
    // in reverse order with every third one twice (as assimp splits seams).
    const Eigen::Matrix3d R = (Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished();
    const double s = 0.01;
    const Eigen::Vector3d t(0.5, -2, 3);
    const auto to_deform = [&](const json& pts) {
      std::vector<Eigen::Vector3d> out;
      for (size_t j = pts.size(); j-- > 0;) {
        const Eigen::Vector3d y(pts[j][0].get<double>(), pts[j][1].get<double>(), pts[j][2].get<double>());
        const Eigen::Vector3d x = R.transpose() * (y - t) / s;
        out.push_back(x);
        if (j % 3 == 0) out.push_back(x);
      }
      return out;
    };
    write_obj(dir / "rest.obj", to_deform(b["rest"]));
    std::string pairs;
    std::vector<std::vector<Eigen::Vector3d>> frames;
    for (const auto& fr : b["frames"]) {
      const std::string bf = std::to_string(fr["blender_frame"].get<int>());
      frames.push_back(to_deform(fr["positions"]));
      write_obj(dir / ("f" + bf + ".obj"), frames.back());
      pairs += " " + bf + "='" + (dir / ("f" + bf + ".obj")).string() + "'";
    }
    json c = compare(dir, "'" + (dir / "rest.obj").string() + "'" + pairs);
    CHECK(c["max_error"].get<double>() < 1e-9);
    CHECK(std::abs(c["scale"].get<double>() - s) < 1e-9 * s);
    // One vertex of the last frame moved by 1e-4 of the diagonal: found, at its size.
    const json& rest = b["rest"];
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& p : rest)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k].get<double>());
        hi[k] = std::max(hi[k], p[k].get<double>());
      }
    const double diag = (hi - lo).norm();
    frames.back()[0][0] += 1e-4 * diag / s;
    const std::string last = std::to_string(b["frames"].back()["blender_frame"].get<int>());
    write_obj(dir / ("f" + last + ".obj"), frames.back());
    c = compare(dir, "'" + (dir / "rest.obj").string() + "'" + pairs);
    CHECK(c["max_error"].get<double>() == Approx(1e-4).epsilon(1e-3));
  }
}

TEST_CASE("lbs with the asset's weights equals Blender's armature deformation (6 frames per Debian rig)") {
  for (const std::string rig : kRigs) {
    const fs::path dir = fresh_dir("blender-rig-lbs-" + fs::path(rig).stem().string());
    const json b = blender_dump(rig, dir);
    if (b.is_null()) continue;
    // Frame convention of issue 16: job frame n samples t = (n - 1) / fps; Blender frame B is
    // t = B / scene fps (glTF, and FBX imported with anim_offset 0), so with the job's fps = the
    // scene's, n = B + 1.
    const json job = {{"kind", "skeletal"},
                      {"rig", (kModels / rig).string()},
                      {"method", "lbs"},
                      {"weights", "asset"},
                      {"fps", b["fps"]},
                      {"output", {{"mesh", (dir / "frame.####.obj").string()}}}};
    deform::write_text_atomic((dir / "job.json").string(), job.dump(1));
    const CliResult v = run_deform("validate '" + (dir / "job.json").string() + "'");
    INFO(v.out);
    REQUIRE(v.code == 0);
    std::string frames, pairs;
    for (const auto& fr : b["frames"]) {
      const int bf = fr["blender_frame"].get<int>();
      char name[32];
      std::snprintf(name, sizeof name, "frame.%04d.obj", bf + 1);
      frames += (frames.empty() ? "" : ",") + std::to_string(bf + 1);
      pairs += " " + std::to_string(bf) + "='" + (dir / name).string() + "'";
    }
    const CliResult r = run_deform("-q run '" + (dir / "job.json").string() + "' --frames " + frames);
    INFO(r.out);
    REQUIRE(r.code == 0);
    // FBX: matched by rest position, deform's bind-pose mesh of the rig (`export rest`) against
    // Blender's undeformed mesh, through one fitted similarity (the importers' axes and units).
    // glTF: matched at t = 0 instead. Blender's glTF importer moves the skin's bind offset into the
    // mesh object (simple_skin's joints sit 0.5 from their inverse bind matrices, so its undeformed
    // mesh in Blender is the file's mesh shifted by 0.5), which a rest fit would count twice.
    const bool gltf = fs::path(rig).extension() == ".gltf";
    const CliResult e = run_deform("-q export rest '" + (dir / "job.json").string() + "' -o '" + (dir / "rest.obj").string() + "'");
    INFO(e.out);
    REQUIRE(e.code == 0);
    const std::string match = gltf ? "--match-at " + std::to_string(b["frames"][0]["blender_frame"].get<int>())
                                   : "'" + (dir / "rest.obj").string() + "'";
    const json c = compare(dir, match + pairs);
    if (!gltf) CHECK(c["rest_error"].get<double>() < 1e-5);
    CHECK(c["max_error"].get<double>() < 1e-5);
  }
}
