// The .glb output against a real client: Blender imports deform's file, its depsgraph evaluates the
// morph-weight animation at frame f, and the evaluated mesh equals deform's OBJ of frame f to float
// precision (issue 16, "Must show").
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "blender/blender_run.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/obj_texcoords.hpp"
#include "support/configs.hpp"
#include "support/scratch.hpp"

using namespace deform_test;

namespace {

/// Run `config`'s job for `frames` with output.gltf, import the .glb in Blender at the Blender frames
/// (n - first) * 24 / fps, and compare with the OBJ frames.
void check_glb_in_blender(const std::string& config, const std::string& frames, const std::vector<int>& numbers,
                          bool textured) {
  const std::string why = blender_unavailable();
  if (!why.empty()) return print_skip("glb in Blender (" + config + ")", why);
  const auto dir = fresh_dir("blender-glb-" + config);
  nlohmann::json job = relocated_config(kConfigsDir / (config + ".json"));
  const nlohmann::json output = {{"mesh", "x.obj"}, {"gltf", (dir / "seq.glb").string()}};
  const std::string job_file = write_config_copy(job, output, dir, "frame", false);
  const CliResult run = run_deform("-q run '" + job_file + "' --frames " + frames + " --cache '" + (dir / "cache").string() + "'");
  INFO(run.out);
  REQUIRE(run.code == 0);
  std::string args = "'" + (dir / "seq.glb").string() + "' '" + (dir / "blender.json").string() + "'";
  for (int n : numbers) args += " " + std::to_string(n - numbers.front());  // fps 24 = the scene's
  const CliResult b = run_blender_script("glb_frames.py", args);
  INFO(b.out);
  REQUIRE(b.code == 0);
  const nlohmann::json got = read_json(dir / "blender.json");
  CHECK(got["fps"].get<double>() == 24.0);
  for (int n : numbers) {
    char name[32];
    std::snprintf(name, sizeof name, "frame.%04d.obj", n);
    deform::MeshReadOptions opt;
    opt.check = false;
    const deform::TriMesh m = deform::read_mesh((dir / name).string(), opt);
    const auto& pts = got["frames"][std::to_string(n - numbers.front())];
    const double diag = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
    double worst = 0;
    if (pts.size() == static_cast<size_t>(m.V.rows())) {  // one glTF vertex per OBJ vertex, in order
      for (Eigen::Index i = 0; i < m.V.rows(); ++i)
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(pts[i][k].get<double>() - m.V(i, k)));
    } else {
      // A rig's UV seams split vertices in the .glb (gltf/corner_split.hpp): every glTF vertex sits
      // on an OBJ vertex, and every OBJ vertex has one on it.
      REQUIRE(pts.size() > static_cast<size_t>(m.V.rows()));
      Eigen::MatrixXd P(static_cast<Eigen::Index>(pts.size()), 3);
      for (Eigen::Index i = 0; i < P.rows(); ++i)
        for (int k = 0; k < 3; ++k) P(i, k) = pts[static_cast<size_t>(i)][k].get<double>();
      const auto nearest = [](const Eigen::MatrixXd& from, const Eigen::MatrixXd& to) {
        double w = 0;
        for (Eigen::Index i = 0; i < from.rows(); ++i) w = std::max(w, std::sqrt((to.rowwise() - from.row(i)).rowwise().squaredNorm().minCoeff()));
        return w;
      };
      worst = std::max(nearest(P, m.V), nearest(m.V, P));
    }
    std::printf("%s frame %d: Blender's evaluated .glb vs deform's OBJ: max |d| / bbox diagonal = %.3g\n",
                config.c_str(), n, worst / diag);
    CHECK(worst / diag < 1e-6);
    if (textured && n == numbers.front()) {
      const Eigen::MatrixXd uv = deform::read_obj_texcoords((dir / name).string());
      REQUIRE(got["uv"].size() == static_cast<size_t>(uv.rows()));
      double du = 0;
      for (Eigen::Index i = 0; i < uv.rows(); ++i)
        for (int k = 0; k < 2; ++k) du = std::max(du, std::abs(got["uv"][i][k].get<double>() - uv(i, k)));
      CHECK(du < 1e-6);  // float texture coordinates, v up in both
    }
  }
}

}  // namespace

TEST_CASE("Blender plays a skeletal .glb: evaluated at frame f it is deform's OBJ of frame f (cylinder, lbs)") {
  check_glb_in_blender("cylinder-twist-lbs", "1-49x12", {1, 13, 25, 37, 49}, false);
}

TEST_CASE("Blender plays a planar .glb as a textured mesh: frame f is deform's OBJ of frame f (horse, Cauchy-Green)") {
  check_glb_in_blender("horse-cauchy-green", "1-12", {1, 4, 7, 10, 12}, true);
}

TEST_CASE("Blender plays the .glb of a real character: an FBX rig by lbs with its own weights, frame f = deform's OBJ") {
  check_glb_in_blender("rig-fbx-lbs", "1-21x5", {1, 6, 11, 16, 21}, false);
}

TEST_CASE("Blender plays the .glb of a glTF skin through the Poisson stitching: frame f = deform's OBJ") {
  check_glb_in_blender("rig-gltf-poisson", "1-133x33", {1, 34, 67, 100, 133}, false);
}
