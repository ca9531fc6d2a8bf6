// The psd baseline through `deform` on the bending arm ([LCF00], thesis Fig. 2.5c): it reproduces an
// example at the example's pose (the interpolation property of PSD, through the whole pipeline),
// the leave-one-out comparison with `context` runs and is reported (docs/PERFORMANCE.md, "PSD
// baseline"), and an example with the wrong vertex count is refused with exit 2 naming the file and
// the field.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bending_arm_job.hpp"
#include "mesh/mesh_io.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;
using deform_test::bending_arm_data;
using deform_test::bending_arm_frame;
using deform_test::bending_arm_job;

namespace {
double diagonal(const Eigen::MatrixXd& V) { return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm(); }
double rms_over_diagonal(const Eigen::MatrixXd& X, const Eigen::MatrixXd& T) {
  return std::sqrt((X - T).rowwise().squaredNorm().mean()) / diagonal(T);
}
}  // namespace

TEST_CASE("psd on the arm returns each example at its own pose, and lbs where the pose is the rest pose") {
  const ScratchDir dir("psd-arm-examples");
  const std::string W = bending_arm_data(dir);
  REQUIRE(run_deform("-q run " + bending_arm_job(dir, W, "psd", {45, 90}, {45, 90, 0}, "psd")).code == 0);
  const Eigen::MatrixXd e45 = deform::read_mesh(W + "example045.obj").V, e90 = deform::read_mesh(W + "example090.obj").V;
  const double d = diagonal(e45);
  CHECK((bending_arm_frame(dir, "psd", 1) - e45).cwiseAbs().maxCoeff() < 1e-7 * d);
  CHECK((bending_arm_frame(dir, "psd", 2) - e90).cwiseAbs().maxCoeff() < 1e-7 * d);
  CHECK((bending_arm_frame(dir, "psd", 3) - deform::read_mesh(W + "rest.obj").V).cwiseAbs().maxCoeff() < 1e-7 * d);
}

TEST_CASE("leave-one-out on the arm: psd beside context, one example encoded, posed at the other's angle") {
  const ScratchDir dir("psd-arm-leave-one-out");
  const std::string W = bending_arm_data(dir);
  struct Case {
    int kept, posed;
  };
  for (const Case c : {Case{45, 90}, Case{90, 45}}) {
    const std::string tag = std::to_string(c.kept) + "-" + std::to_string(c.posed);
    for (const char* m : {"psd", "context"})
      REQUIRE(run_deform("-q run " + bending_arm_job(dir, W, m, {c.kept}, {c.posed}, std::string(m) + tag)).code == 0);
    char t[32];
    std::snprintf(t, sizeof t, "truth%03d.obj", c.posed);
    const Eigen::MatrixXd T = deform::read_mesh(W + t).V;
    const double psd = rms_over_diagonal(bending_arm_frame(dir, "psd" + tag, 1), T);
    const double context = rms_over_diagonal(bending_arm_frame(dir, "context" + tag, 1), T);
    WARN("arm leave-one-out, example " << c.kept << " kept, posed at " << c.posed << " deg: RMS / diagonal psd " << psd
                                       << ", context (100% anchors) " << context);
    CHECK(std::isfinite(psd));
    CHECK(std::isfinite(context));
  }
}

TEST_CASE("psd refuses an example with the wrong vertex count (exit 2, the file and /examples/i/mesh)") {
  const ScratchDir dir("psd-arm-bad");
  const std::string W = bending_arm_data(dir);
  const std::string tri = (dir / "triangle.obj").string();
  std::ofstream(tri) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  nlohmann::json j = nlohmann::json::parse(std::ifstream(bending_arm_job(dir, W, "psd", {45, 90}, {45}, "bad")));
  j["examples"][1]["mesh"] = tri;
  const std::string bad = (dir / "bad-count.json").string();
  std::ofstream(bad) << j.dump(2);
  for (const char* command : {"validate ", "-q run "}) {
    const deform_test::CliResult r = run_deform(command + bad);
    INFO(r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, "triangle.obj"));
    CHECK(has(r.out, "3 vertices"));
    CHECK(has(r.out, "/examples/1/mesh"));
  }
  CHECK_FALSE(fs::exists(dir / "bad"));
  j = nlohmann::json::parse(std::ifstream(bending_arm_job(dir, W, "psd", {45}, {45}, "bad")));
  j["anchors"]["fraction"] = 0.5;  // the context method's field: unknown to psd
  std::ofstream(bad) << j.dump(2);
  const deform_test::CliResult r = run_deform("validate " + bad);
  CHECK(r.code == 2);
  CHECK(has(r.out, "anchors"));
}
