#pragma once
// The generic contract of a skeletal method unit (skeletal_job/skeletal_method.hpp), checked the same
// way for every method of the registry (tests/skeletal_job) and for a method a test adds itself
// (tests/cli/test_method_extension.cpp): its fields are its own, its checks and frames answer, the
// identity pose returns the rest mesh, a frame is deterministic, and an anchors stage is cached.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.hpp"
#include "job/job.hpp"
#include "skeletal_job/skeletal_kind.hpp"
#include "skeletal_job/skeletal_methods.hpp"
#include "skeletal_job/skeletal_precompute.hpp"
#include "skeletal_job/skeletal_validate.hpp"
#include "skinning/rotation_keys.hpp"
#include "skinning/skeleton.hpp"

namespace deform_test {

/// The pose of every bone at rest: identity transforms, zero rotation vectors.
inline deform::SkeletalFramePose rest_pose(int bones) {
  deform::SkeletalFramePose pose;
  pose.transforms.assign(static_cast<size_t>(bones), Eigen::Affine3d::Identity());
  pose.relative_rotvecs = Eigen::MatrixXd::Zero(bones, 3);
  return pose;
}

/// Checks the contract on the job object `j` read from `file` (relative paths against its folder).
/// @param cache_dir  a scratch folder for the stage cache (the anchors stage is run twice)
inline void check_skeletal_contract(const nlohmann::json& j, const std::string& file, const std::string& cache_dir) {
  using namespace deform;
  const std::string dir = std::filesystem::path(file).parent_path().string();
  const Job job = parse_job(j.dump(), file, dir);

  // The method reads its own fields: a field nobody reads is refused with its JSON path.
  nlohmann::json typo = j;
  typo["bogus_field"] = 1;
  CHECK_THROWS_WITH(make_skeletal_method(parse_job(typo.dump(), file, dir)),
                    Catch::Contains(file + ": /bogus_field: unknown field"));

  // Frames, input files, validate.
  const std::vector<int> frames = skeletal_job_frames(job);
  REQUIRE(!frames.empty());
  CHECK(skeletal_frame_span(job) == std::make_pair(frames.front(), frames.back()));
  for (const std::string& f : skeletal_input_files(job)) CHECK(std::filesystem::is_regular_file(f));
  nlohmann::json warnings = nlohmann::json::array();
  const nlohmann::json v = validate_skeletal(job, warnings);
  REQUIRE(v.contains("conditioning"));
  if (!v["conditioning"].contains("skipped")) CHECK(v["conditioning"]["lambda_min"].get<double>() > 0);

  // Prepared to solve: the identity pose gives the rest mesh, and a frame is the same bytes twice.
  StageCache cache(cache_dir);
  const SkeletalPrecompute pre = skeletal_precompute(job, cache);
  const auto method = make_skeletal_method(job);
  nlohmann::json summary;
  method->prepare(pre, cache, Stage::kSolve, summary);
  nlohmann::json report;
  const Eigen::MatrixXd& V = pre.in.rest.V;
  const Eigen::MatrixXd X = method->solve(rest_pose(pre.in.skeleton.bone_count()), report);
  REQUIRE(X.rows() == V.rows());
  REQUIRE(X.cols() == 3);
  const double diagonal = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  CHECK((X - V).cwiseAbs().maxCoeff() < 1e-9 * diagonal);
  SkeletalFramePose bent = rest_pose(pre.in.skeleton.bone_count());
  bent.relative_rotvecs(bent.relative_rotvecs.rows() - 1, 2) = 0.5;
  bent.transforms = forward_kinematics(pre.in.skeleton, quaternions_from_rotation_vectors(bent.relative_rotvecs));
  const Eigen::MatrixXd Y1 = method->solve(bent, report), Y2 = method->solve(bent, report);
  REQUIRE(Y1.allFinite());
  CHECK(std::memcmp(Y1.data(), Y2.data(), sizeof(double) * static_cast<size_t>(Y1.size())) == 0);

  // An anchors stage is a stage: computed once, then a cache hit for the next task.
  if (method->has_anchors_stage()) {
    const int hits = cache.stats().hits;
    nlohmann::json again;
    make_skeletal_method(job)->prepare(pre, cache, Stage::kAnchors, again);
    CHECK(cache.stats().hits > hits);
  }
}

}  // namespace deform_test
