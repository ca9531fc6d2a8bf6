#pragma once
// Jobs on the bending arm of data-gen/bending_arm.py (thesis Fig. 2.5c: two bones, examples at 45 and
// 90 degrees, ground truth beyond them), shared by the context, psd and pin tests.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mesh/mesh_io.hpp"

namespace deform_test {

/// Generate the arm's data into `dir`/data; returns that folder with a trailing slash.
inline std::string bending_arm_data(const std::filesystem::path& dir) {
  REQUIRE(std::system(("python3 " DEFORM_SOURCE_DIR "/data-gen/bending_arm.py " + (dir / "data").string() + " > /dev/null").c_str()) == 0);
  return (dir / "data").string() + "/";
}

/// A job on the arm (data in W), written as `dir`/`name`.json: `examples` at those elbow angles
/// (degrees), frames 1.. posed at `angles`, meshes to `dir`/`name`/arm.####.obj, the cache in
/// `dir`/cache; a context job's anchors at `anchor_fraction`; `fields` (say {"pin": ...}) added last.
inline std::string bending_arm_job(const std::filesystem::path& dir, const std::string& W, const std::string& method,
                                   const std::vector<int>& examples, const std::vector<int>& angles,
                                   const std::string& name, double anchor_fraction = 1.0,
                                   const nlohmann::json& fields = nlohmann::json::object()) {
  nlohmann::json j;
  j["kind"] = "skeletal";
  j["rest"] = W + "rest.obj";
  j["skeleton"] = W + "skeleton.tgf";
  j["handles"] = W + "handles.dmat";
  j["root"] = 0;
  j["method"] = method;
  if (!examples.empty()) j["examples"] = nlohmann::json::array();
  for (int a : examples) {
    char mesh[32];
    std::snprintf(mesh, sizeof mesh, "example%03d.obj", a);
    j["examples"].push_back({{"mesh", W + mesh}, {"pose", {{0, 0, 0}, {0, -a, 0}}}});
  }
  if (method == "context") j["anchors"]["fraction"] = anchor_fraction;
  j["poses"]["keys"] = nlohmann::json::array();
  for (size_t f = 0; f < angles.size(); ++f) j["poses"]["keys"].push_back({{"frame", f + 1}, {"bones", {{"1", {0, -angles[f], 0}}}}});
  j["output"]["mesh"] = (dir / name / "arm.####.obj").string();
  j["cache"] = (dir / "cache").string();
  j.update(fields);
  const std::string p = (dir / (name + ".json")).string();
  std::ofstream(p) << j.dump(2);
  return p;
}

/// Frame `f` of a bending_arm_job named `name`.
inline Eigen::MatrixXd bending_arm_frame(const std::filesystem::path& dir, const std::string& name, int f) {
  char file[32];
  std::snprintf(file, sizeof file, "arm.%04d.obj", f);
  return deform::read_mesh((dir / name / file).string()).V;
}

}  // namespace deform_test
