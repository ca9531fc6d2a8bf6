// The planar method registry: every registered method keeps the contract of a unit
// (support/planar_contract.hpp) on the smallest example job of configs/ that uses it, and an unknown
// name is refused at /method with the registry's names.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "planar_job/planar_methods.hpp"
#include "support/configs.hpp"
#include "support/method_configs.hpp"
#include "support/planar_contract.hpp"

using namespace deform;
namespace fs = std::filesystem;


TEST_CASE("every registered planar method ships an example job and keeps the unit's contract on it") {
  const std::vector<std::string> names = planar_method_names();
  REQUIRE(!names.empty());
  for (const std::string& name : names) {
    DYNAMIC_SECTION(name) {
      const std::string config = deform_test::smallest_method_config("planar", name);
      INFO("configs/ has no planar job with \"method\": \"" << name << "\"; every method ships one");
      REQUIRE(!config.empty());
      INFO(config);
      deform_test::check_planar_contract(deform_test::read_json(config), config);
    }
  }
}

TEST_CASE("an unknown planar method is refused at /method, naming every registered one") {
  const std::string config = deform_test::smallest_method_config("planar", planar_method_names().front());
  nlohmann::json j = deform_test::read_json(config);
  j["method"] = "no-such-method";
  const Job job = parse_job(j.dump(), "job.json", fs::path(config).parent_path().string());
  std::string list;
  for (const std::string& n : planar_method_names()) list += (list.empty() ? "" : ", ") + n;
  CHECK_THROWS_AS(make_planar_method(job), JobError);
  CHECK_THROWS_WITH(make_planar_method(job), Catch::Contains("job.json: /method: 'no-such-method' is not one of: " + list));
}
