// K evaluated a block of points at a time (above --max-memory) gives the bytes of K evaluated whole:
// a blocked run writes the frames of an unblocked one (that every method's rows depend on their own
// point alone is part of the registry's contract, tests/planar_job/test_planar_method_contract.cpp).
#include <catch2/catch.hpp>

#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/blob.hpp"
#include "core/memory_budget.hpp"
#include "core/row_blocked_product.hpp"
#include "planar_job/planar_inputs.hpp"
#include "planar_job/planar_methods.hpp"
#include "pipeline/run_job.hpp"
#include "pipeline/pipeline_fixtures.hpp"

using namespace deform;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const json kSquare = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};

json job_of(const std::string& method) {
  json j = {{"kind", "planar"}, {"cage", {{"points", kSquare}}}, {"method", method}, {"density", 4.0},
            {"output", {{"mesh", "out/p.####.obj"}, {"report", "out/report.json"}}}};
  const json moved = {{0, 0}, {120, 0}, {100, 100}, {0, 100}};
  j["keys"] = {{{"frame", 1}, {"cage", kSquare}}, {{"frame", 3}, {"cage", moved}}};
  if (method == "conformal") j["refine"] = {{"mode", "uniform"}, {"pieces", 32}};
  return j;
}

bool same_bytes(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(std::complex<double>) * static_cast<size_t>(a.size())) == 0;
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

TEST_CASE("row_blocked_product: the product, and a row's bytes whatever rows come with it") {
  const Eigen::MatrixXcd A = Eigen::MatrixXcd::Random(1000, 37), B = Eigen::MatrixXcd::Random(37, 23);
  const Eigen::MatrixXcd C = row_blocked_product(A, B);
  CHECK((C - A * B).cwiseAbs().maxCoeff() < 1e-12);
  const Eigen::Index r0 = 2 * kProductRowBlock;
  CHECK(same_bytes(row_blocked_product(A.middleRows(r0, A.rows() - r0), B), C.bottomRows(A.rows() - r0)));
}

TEST_CASE("a planar run above --max-memory evaluates K in blocks and writes the frames of a whole-K run") {
  for (const std::string method : {"szego", "conformal"}) {
    INFO(method);
    const deform_test::ScratchDir dir("planar_blocks_" + method);
    json j = job_of(method);
    j["density"] = 0.7;  // about 33,000 points
    std::string reports[2], frames[2];
    for (int blocked = 0; blocked < 2; ++blocked) {
      j["output"]["mesh"] = "out" + std::to_string(blocked) + "/p.####.obj";
      j["output"]["report"] = "out" + std::to_string(blocked) + "/report.json";
      // K of 33,000 points by 4 (szego) or ~130 (conformal) columns is 2 MB or 70 MB: a 3 MB budget
      // blocks the first, 64 MB the second, and leaves the derivative samples room.
      set_memory_budget(blocked ? (method == "szego" ? 3e6 : 64e6) : 0);
      RunOptions o;
      o.cache_dir = (dir / ("cache" + std::to_string(blocked))).string();
      const RunSummary s = run_job(deform_test::write_and_load(dir, j), o);
      set_memory_budget(0);
      CHECK(s.frames_failed == 0);
      reports[blocked] = file_bytes(dir / ("out" + std::to_string(blocked)) / "report.json");
      for (int f = 1; f <= 3; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "p.%04d.obj", f);
        frames[blocked] += file_bytes(dir / ("out" + std::to_string(blocked)) / name);
      }
    }
    const json rep0 = json::parse(reports[0]), rep1 = json::parse(reports[1]);
    CHECK_FALSE(rep0["precompute"].contains("coordinates_in_blocks"));
    REQUIRE(rep1["precompute"].contains("coordinates_in_blocks"));
    CHECK(rep1["precompute"]["coordinates_in_blocks"]["blocks"].get<int>() > 1);
    CHECK(rep0["precompute"]["points"] == rep1["precompute"]["points"]);
    CHECK(frames[0].size() > 100000);
    CHECK(frames[0] == frames[1]);
  }
}

TEST_CASE("parse_memory_size reads sizes in powers of 1024 and refuses what is none") {
  CHECK(parse_memory_size("4G") == 4.0 * 1024 * 1024 * 1024);
  CHECK(parse_memory_size("512M") == 512.0 * 1024 * 1024);
  CHECK(parse_memory_size("1.5GiB") == 1.5 * 1024 * 1024 * 1024);
  CHECK(parse_memory_size("800mb") == 800.0 * 1024 * 1024);
  CHECK(parse_memory_size("2000000000") == 2e9);
  CHECK(parse_memory_size("64k") == 65536);
  for (const char* bad : {"", "G", "-1G", "0", "4X", "4GG", "nan", "inf", "1e400"}) CHECK(parse_memory_size(bad) < 0);
  CHECK(available_memory_bytes() > 1e8);
  CHECK(default_memory_budget() == 0.5 * available_memory_bytes());
}
