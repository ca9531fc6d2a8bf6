// Planar jobs with a generated `"checkerboard"` source (configs/README.md): the warp of an identity
// key reproduces the generated pattern (Cauchy-Green coordinates reproduce the identity), a second
// run on the same cache with another pattern warps the new one (the coordinates entry, which does not
// depend on the image, is reused without holding a stale image), and bad sources are refused by
// `deform validate` and `run` with exit 2 naming the field.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "raster/checkerboard.hpp"
#include "raster/image.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::has;
using deform_test::run_deform;
using deform_test::ScratchDir;
using nlohmann::json;

namespace {
json square_job(const fs::path& dir, int squares) {
  const json square = {{20, 20}, {100, 20}, {100, 100}, {20, 100}};
  return json{{"kind", "planar"},
              {"method", "cauchy-green"},
              {"checkerboard", {{"size", {120, 110}}, {"squares", squares}}},
              {"cage", {{"points", square}}},
              {"density", 6},
              {"keys", {{{"frame", 1}, {"cage", square}}}},
              {"output", {{"image", (dir / "out/square.####.exr").string()}, {"pixel", "float"}}}};
}

std::string write_job(const fs::path& dir, const json& j) {
  const std::string path = (dir / "job.json").string();
  deform::write_text_atomic(path, j.dump(1));
  return path;
}

// Largest channel difference between the warped frame and the generated pattern over the pixels
// at least 3 px inside the cage and 2 px from any square's edge (where the texture filter blends).
double identity_warp_error(const deform::Image& warped, int squares) {
  const deform::Image src = deform::checkerboard_image(120, 110, squares);
  REQUIRE(warped.width == src.width);
  REQUIRE(warped.height == src.height);
  const double side = 120.0 / squares;
  double worst = 0;
  int compared = 0;
  for (int y = 23; y < 97; ++y)
    for (int x = 23; x < 97; ++x) {
      const double fx = std::fmod(x + 0.5, side), fy = std::fmod(y + 0.5, side);
      if (fx < 2 || fx > side - 2 || fy < 2 || fy > side - 2) continue;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, double(std::abs(warped.pixel(x, y)[c] - src.pixel(x, y)[c])));
      ++compared;
    }
  REQUIRE(compared > 1000);
  return worst;
}
}  // namespace

TEST_CASE("a checkerboard job's identity key reproduces the pattern, and a new pattern on the same cache is warped anew") {
  const ScratchDir dir("checkerboard-jobs");
  for (int squares : {6, 8}) {
    INFO(squares << " squares");
    const CliResult r = run_deform("-q --cache " + dir.file("cache") + " run " + write_job(dir, square_job(dir, squares)));
    INFO(r.out);
    REQUIRE(r.code == 0);
    const deform::Image warped = deform::read_image(dir.file("out/square.0001.exr"));
    CHECK(identity_warp_error(warped, squares) < 1e-3);
  }
}

TEST_CASE("bad checkerboard sources are refused by validate and run with exit 2, naming the field") {
  const ScratchDir dir("checkerboard-refusals");
  struct Case {
    json change;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{{"checkerboard", {{"size", {0, 110}}, {"squares", 6}}}}, "job.json: /checkerboard/size/0: expected a width of 1..4096 pixels"},
      {{{"checkerboard", {{"size", {120, 4097}}, {"squares", 6}}}}, "job.json: /checkerboard/size/1: expected a height of 1..4096 pixels"},
      {{{"checkerboard", {{"size", {120, 110}}, {"squares", 121}}}}, "job.json: /checkerboard/squares: expected 1..120 squares"},
      {{{"image", "photo.png"}}, "job.json: /checkerboard: give one source image"},
      {{{"checkerboard", {{"size", {10, 10}}, {"squares", 2}}}}, "job.json: /cage: the cage lies outside the image the checkerboard (10 x 10)"},
  };
  for (const Case& c : cases) {
    json j = square_job(dir, 6);
    j.update(c.change);
    const std::string job = write_job(dir, j);
    for (const char* command : {"validate ", "run "}) {
      const CliResult r = run_deform(std::string("-q --cache ") + dir.file("cache") + " " + command + job);
      INFO(command << c.change.dump() << ": " << r.out);
      CHECK(r.code == 2);
      CHECK(has(r.out, c.message));
    }
  }
  CHECK(!fs::exists(dir / "out"));
}
