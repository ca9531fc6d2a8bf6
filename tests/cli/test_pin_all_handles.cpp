// `pin: all-handles` through `deform run` on the bending arm (thesis 2.7, Fig. 2.7 "no examples"):
// the translational gap between a limb and its joint, measured as the largest distance of a handle
// vertex from its bone's rigid image (the rotation about the elbow computed here, independent of the
// rig), against `translation` and `root-handle`; and validate names the system it estimates.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bending_arm_job.hpp"
#include "mesh/dmat_io.hpp"
#include "mesh/mesh_io.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::run_deform;
using deform_test::ScratchDir;

namespace {
constexpr int kAngles[] = {45, 90, 120, 135};

std::string arm_job(const fs::path& dir, const std::string& W, const std::string& pin) {
  return deform_test::bending_arm_job(dir, W, "poisson", {}, {std::begin(kAngles), std::end(kAngles)}, pin, 1.0, {{"pin", pin}});
}

/// The joint gap over the bbox diagonal: max over handle vertices of |x_v - T_bone(v) rest_v|; bone 0
/// stays put, bone 1 (the forearm) turns by -angle about y around the elbow (1, 0, 0).
double joint_gap(const Eigen::MatrixXd& X, const Eigen::MatrixXd& rest, const Eigen::VectorXi& handles, int angle) {
  const Eigen::Vector3d elbow(1, 0, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-angle * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  double gap = 0;
  for (int v = 0; v < rest.rows(); ++v) {
    if (handles(v) < 0) continue;
    const Eigen::Vector3d p = rest.row(v).transpose();
    const Eigen::Vector3d image = handles(v) == 0 ? p : Eigen::Vector3d(R * (p - elbow) + elbow);
    gap = std::max(gap, (X.row(v).transpose() - image).norm());
  }
  return gap / (rest.colwise().maxCoeff() - rest.colwise().minCoeff()).norm();
}
}  // namespace

TEST_CASE("bending arm without examples: all-handles closes the limb-to-joint gap of Fig. 2.7") {
  const ScratchDir dir("pin-all-handles-arm");
  const std::string W = deform_test::bending_arm_data(dir);
  const Eigen::MatrixXd rest = deform::read_mesh(W + "rest.obj").V;
  const Eigen::VectorXi handles = deform::read_dmat(W + "handles.dmat").col(0).cast<int>();
  REQUIRE(handles.maxCoeff() == 1);
  for (const char* pin : {"translation", "root-handle", "all-handles"})
    REQUIRE(run_deform("-q run " + arm_job(dir, W, pin)).code == 0);
  for (int f = 0; f < 4; ++f) {
    double gap[3], truth[3];
    int m = 0;
    for (const char* pin : {"translation", "root-handle", "all-handles"}) {
      const Eigen::MatrixXd X = deform_test::bending_arm_frame(dir, pin, f + 1);
      gap[m] = joint_gap(X, rest, handles, kAngles[f]);
      char t[32];
      std::snprintf(t, sizeof t, "truth%03d.obj", kAngles[f]);
      const Eigen::MatrixXd T = deform::read_mesh(W + t).V;
      truth[m++] = std::sqrt((X - T).rowwise().squaredNorm().mean()) /
                   (T.colwise().maxCoeff() - T.colwise().minCoeff()).norm();
    }
    WARN("arm at " << kAngles[f] << " deg: joint gap / diagonal translation " << gap[0] << ", root-handle " << gap[1]
                   << ", all-handles " << gap[2] << "; RMS to the ground truth / diagonal " << truth[0] << ", "
                   << truth[1] << ", " << truth[2]);
    // Positional constraints hold the handle vertices on their bones (exactly, up to the OBJ's digits).
    CHECK(gap[2] < 1e-6);
    // Gradients alone leave the forearm translated off its joint (the gap the thesis describes).
    CHECK(gap[0] > 100 * gap[2]);
    CHECK(gap[1] > 100 * gap[2]);
  }
}

TEST_CASE("validate names the all-handles system; a bad pin is refused with exit 2") {
  const ScratchDir dir("pin-all-handles-validate");
  const std::string W = deform_test::bending_arm_data(dir);
  const deform_test::CliResult r = run_deform("validate " + arm_job(dir, W, "all-handles"));
  CHECK(r.code == 0);
  CHECK(deform_test::has(r.out, "every handle vertex pinned"));
  nlohmann::json j = nlohmann::json::parse(std::ifstream(arm_job(dir, W, "all-handles")));
  j["pin"] = "every-vertex";
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << j.dump(2);
  const deform_test::CliResult b = run_deform("validate " + bad);
  CHECK(b.code == 2);
  CHECK(deform_test::has(b.out, "/pin: 'every-vertex' is not one of: translation, root-handle, all-handles"));
}
