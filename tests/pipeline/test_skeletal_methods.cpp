// The skeletal method registry: every method a job can name is registered, an unknown name is
// refused at /method, and the baselines do not build the Poisson factor they never use.
#include <catch2/catch.hpp>

#include <string>

#include "core/error.hpp"
#include "pipeline/prepared_job.hpp"
#include "pipeline/skeletal_method.hpp"

using namespace deform;

TEST_CASE("skeletal registry: poisson, lbs, dqs, context registered; an unknown name refused at /method") {
  Job job;
  job.file = "job.json";
  for (const char* name : {"poisson", "lbs", "dqs", "context"}) CHECK(std::string(find_skeletal_method(job, name).name) == name);
  CHECK(skeletal_methods().size() == 4);
  CHECK_THROWS_AS(find_skeletal_method(job, "arap"), JobError);
  CHECK_THROWS_WITH(find_skeletal_method(job, "arap"),
                    Catch::Contains("job.json: /method") && Catch::Contains("'arap'") && Catch::Contains("poisson, lbs, dqs, context"));
}

TEST_CASE("skeletal registry: LBS and DQS precompute without the Poisson factor, poisson with it") {
  StageCache cache("");
  for (const char* config : {"cylinder-twist-lbs", "cylinder-twist-dqs", "cylinder-twist-poisson"}) {
    INFO(config);
    const Job job = load_job(std::string(DEFORM_SOURCE_DIR) + "/configs/" + config + ".json");
    const PreparedJob p = prepare_skeletal(job, cache, Stage::kPrecompute);
    CHECK(p.summary.contains("factor_nonzeros") == (job.skeletal.method == "poisson"));
    CHECK(p.summary["vertices"].get<int>() == 9999);
  }
}
