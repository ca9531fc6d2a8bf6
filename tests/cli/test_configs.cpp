#include <catch2/catch.hpp>

#include <filesystem>

#include "cli/cli_run.hpp"

namespace fs = std::filesystem;

// Every job in configs/ must validate (C++ validator and configs/schema.json) and run.
TEST_CASE("every job in configs/ validates against the schema and the C++ validator, and runs") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  std::vector<fs::path> jobs;
  for (const auto& e : fs::directory_iterator(configs))
    if (e.path().extension() == ".json" && e.path().filename() != "schema.json") jobs.push_back(e.path());
  std::sort(jobs.begin(), jobs.end());
  REQUIRE(jobs.size() >= 8);
  // The schema check uses Debian's python3-jsonschema (installed by scripts/install_deps.sh).
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "[jsonschema.validate(json.load(open(f)), s) for f in sys.argv[2:]]\" " +
                         (configs / "schema.json").string();
  std::string all;
  for (const auto& j : jobs) all += " " + j.string();
  CHECK(std::system((py + all).c_str()) == 0);
  const fs::path cache = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "configs-cache";
  for (const auto& j : jobs) {
    INFO(j.string());
    const CliResult v = run_deform("validate " + j.string());
    CHECK(v.code == 0);
    const CliResult r = run_deform("-q --cache " + cache.string() + " run " + j.string());
    INFO(r.out);
    CHECK(r.code == 0);
  }
}

TEST_CASE("the schema refuses what the C++ validator refuses: an unknown field, a bad method") {
  const fs::path configs = fs::path(DEFORM_SOURCE_DIR) / "configs";
  const fs::path dir = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / "schema";
  fs::create_directories(dir);
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "j=json.load(open(sys.argv[2])); j.update(json.loads(sys.argv[3])); "
                         "jsonschema.validate(j, s)\" " + (configs / "schema.json").string() + " " +
                         (configs / "human-poisson.json").string() + " ";
  CHECK(std::system((py + "'{}'").c_str()) == 0);
  CHECK(std::system((py + "'{\"metod\": \"lbs\"}' 2>/dev/null").c_str()) != 0);
  CHECK(std::system((py + "'{\"method\": \"szego\"}' 2>/dev/null").c_str()) != 0);
  CHECK(std::system((py + "'{\"cutoff\": 0}' 2>/dev/null").c_str()) != 0);
}
