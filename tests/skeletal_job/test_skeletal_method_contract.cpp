// The skeletal method registry: every registered method keeps the contract of a unit
// (support/skeletal_contract.hpp) on the smallest example job of configs/ that uses it, an unknown
// name is refused at /method with the registry's names, and each method builds only the system it
// declares (the blend baselines no Poisson factor).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "skeletal_job/skeletal_methods.hpp"
#include "skeletal_job/skeletal_pipeline.hpp"
#include "support/configs.hpp"
#include "support/method_configs.hpp"
#include "support/scratch.hpp"
#include "support/skeletal_contract.hpp"

using namespace deform;
namespace fs = std::filesystem;


TEST_CASE("every registered skeletal method ships an example job and keeps the unit's contract on it") {
  const std::vector<std::string> names = skeletal_method_names();
  REQUIRE(!names.empty());
  for (const std::string& name : names) {
    DYNAMIC_SECTION(name) {
      const std::string config = deform_test::smallest_method_config("skeletal", name);
      INFO("configs/ has no skeletal job with \"method\": \"" << name << "\"; every method ships one");
      REQUIRE(!config.empty());
      INFO(config);
      const deform_test::ScratchDir cache("skeletal-contract-" + name);
      deform_test::check_skeletal_contract(deform_test::read_json(config), config, (cache / "cache").string());
    }
  }
}

TEST_CASE("an unknown skeletal method is refused at /method, naming every registered one") {
  const std::string config = deform_test::smallest_method_config("skeletal", skeletal_method_names().front());
  nlohmann::json j = deform_test::read_json(config);
  j["method"] = "no-such-method";
  const Job job = parse_job(j.dump(), "job.json", fs::path(config).parent_path().string());
  std::string list;
  for (const std::string& n : skeletal_method_names()) list += (list.empty() ? "" : ", ") + n;
  CHECK_THROWS_AS(make_skeletal_method(job), JobError);
  CHECK_THROWS_WITH(make_skeletal_method(job), Catch::Contains("job.json: /method: 'no-such-method' is not one of: " + list));
}

TEST_CASE("a method builds the system it declares: only a Poisson-stitch method has a Poisson factor") {
  for (const std::string& name : skeletal_method_names()) {
    INFO(name);
    const std::string config = deform_test::smallest_method_config("skeletal", name);
    REQUIRE(!config.empty());
    const Job job = load_job(config);
    StageCache cache("");
    const PreparedJob p = prepare_skeletal(job, cache, Stage::kPrecompute);
    const bool stitch = make_skeletal_method(job)->system() == SkeletalSystem::kPoissonStitch;
    CHECK(p.summary.contains("factor_nonzeros") == stitch);
    CHECK(p.summary["method"] == name);
  }
}

// Poses beyond rotation: with every bone at one similarity x -> s Q x + t (a root scale, rotation
// and translation that the children inherit) every registered method returns s Q V + t: poisson and
// context blend the stretches to s I and their pins follow the root's transform, lbs blends equal
// affine maps, dqs splits each into the scale about its pivot and the rigid rest.
TEST_CASE("every registered skeletal method moves the mesh by a similarity of the whole skeleton") {
  const Eigen::Affine3d G = Eigen::Translation3d(0.3, -0.2, 0.7) *
                            Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, -1).normalized()) * Eigen::Scaling(1.6);
  for (const std::string& name : skeletal_method_names()) {
    DYNAMIC_SECTION(name) {
      const std::string config = deform_test::smallest_method_config("skeletal", name);
      REQUIRE(!config.empty());
      const deform_test::ScratchDir dir("skeletal-similarity-" + name);
      const Job job = load_job(config);
      StageCache cache((dir / "cache").string());
      const SkeletalPrecompute pre = skeletal_precompute(job, cache);
      const auto method = make_skeletal_method(job);
      nlohmann::json summary, report;
      method->prepare(pre, cache, Stage::kSolve, summary);
      SkeletalFramePose pose = deform_test::rest_pose(pre.in.skeleton.bone_count());
      pose.transforms.assign(pose.transforms.size(), G);
      const Eigen::MatrixXd& V = pre.in.rest.V;
      const Eigen::MatrixXd expect = (V * G.linear().transpose()).rowwise() + G.translation().transpose();
      const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
      CHECK((method->solve(pose, report) - expect).cwiseAbs().maxCoeff() < 1e-9 * diagonal);
    }
  }
}
