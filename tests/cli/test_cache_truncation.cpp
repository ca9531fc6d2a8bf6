// Issue 17: a mapped cache entry truncated in place under a running task raised SIGBUS (exit 135).
// Now the task ends with exit 1 and a message naming the file, and no frame computed after the
// truncation is written.
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <complex>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_deform.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::run_deform;
using deform_test::run_shell;
using deform_test::has;

TEST_CASE("a cache entry truncated under a running task: exit 1 naming the file, no crash") {
  const fs::path dir = deform_test::fresh_dir("cli-cache-truncated");
  nlohmann::json cage = nlohmann::json::array();
  for (std::complex<double> z : {std::complex<double>(10, 10), {10, 290}, {120, 290}, {120, 120}, {290, 120}, {290, 10}})
    cage.push_back({z.real(), z.imag()});
  nlohmann::json keys = nlohmann::json::array();
  keys.push_back({{"frame", 1}, {"cage", cage}});
  nlohmann::json moved = cage;
  moved[3] = {140, 140};
  keys.push_back({{"frame", 200}, {"cage", moved}});
  // About 40,000 points: K is several MB, so the warm run maps it (core/blob.cpp kMapFrom).
  const nlohmann::json job = {{"kind", "planar"}, {"cage", {{"points", cage}}}, {"density", 1.5}, {"keys", keys},
                              {"cache", "cache"}, {"output", {{"mesh", "out/f.####.obj"}}}};
  std::ofstream(dir / "job.json") << job.dump(1);
  const std::string d = dir.string();
  REQUIRE(run_deform("-q precompute " + d + "/job.json").code == 0);
  std::string entry;
  for (const auto& e : fs::directory_iterator(dir / "cache"))
    if (e.path().extension() == ".deformcache") entry = e.path().string();
  REQUIRE(fs::file_size(entry) > (2u << 20));
  // The warm run in the background, its entry truncated once its second frame is out.
  const CliResult r = run_shell("cd '" + d + "' && { '" DEFORM_EXE "' -q --threads 1 run job.json > run.log 2>&1 & pid=$!; "
                                       "while [ ! -e out/f.0002.obj ] && kill -0 $pid 2>/dev/null; do sleep 0.01; done; "
                                       "truncate -s 100 '" + entry + "'; wait $pid; echo \"exit $?\"; cat run.log; }");
  INFO(r.out);
  size_t written = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) written += e.path().extension() == ".obj";
  if (written == 200) {
    WARN("the run finished before the truncation; nothing shown");
    return;
  }
  CHECK(has(r.out, "exit 1"));
  CHECK(has(r.out, entry));
  CHECK(has(r.out, "truncated"));
}
