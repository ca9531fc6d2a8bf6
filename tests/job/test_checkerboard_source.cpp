// The planar `"checkerboard"` source (configs/README.md): read into PlanarJob::checkerboard, every bad
// value refused with exit 2 naming its JSON field.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "job/job.hpp"
#include "job_parse_errors.hpp"

using namespace deform;
using nlohmann::json;
using deform_test::contains;

namespace {
json checkerboard_job(const json& checkerboard) {
  return json{{"kind", "planar"},
              {"checkerboard", checkerboard},
              {"cage", {{"points", {{10, 10}, {90, 10}, {90, 90}, {10, 90}}}}},
              {"keys", {{{"frame", 1}, {"cage", {{10, 10}, {90, 10}, {90, 90}, {10, 90}}}}}},
              {"output", {{"image", "out/p.####.exr"}}}};
}

// The message of parsing `j` (exit 2 checked); empty if it parsed.
std::string error_of(const json& j) { return deform_test::parse_error_of(j, "/tmp"); }
}  // namespace

TEST_CASE("a checkerboard source parses into its size and square count, and serves an image output") {
  const Job job = parse_job(checkerboard_job({{"size", {120, 100}}, {"squares", 6}}).dump(), "job.json", "/tmp");
  CHECK(job.planar.image.empty());
  CHECK(job.planar.checkerboard.width == 120);
  CHECK(job.planar.checkerboard.height == 100);
  CHECK(job.planar.checkerboard.squares == 6);
  // Without a source, an image output is refused; the checkerboard is one.
  json none = checkerboard_job({});
  none.erase("checkerboard");
  CHECK(contains(error_of(none), "an image output needs a source"));
}

TEST_CASE("bad checkerboard sources are refused with exit 2, naming the field") {
  struct Case {
    json checkerboard;
    std::string field, message;
  };
  const std::vector<Case> cases = {
      {{{"size", {0, 100}}, {"squares", 4}}, "/checkerboard/size/0", "expected a width of 1..4096 pixels"},
      {{{"size", {100, 5000}}, {"squares", 4}}, "/checkerboard/size/1", "expected a height of 1..4096 pixels"},
      {{{"size", {100, -3}}, {"squares", 4}}, "/checkerboard/size/1", "expected a height"},
      {{{"size", {100.5, 100}}, {"squares", 4}}, "/checkerboard/size/0", ""},
      {{{"size", {100}}, {"squares", 4}}, "/checkerboard/size", "expected [width, height]"},
      {{{"size", "100x100"}, {"squares", 4}}, "/checkerboard/size", ""},
      {{{"size", {100, 100}}, {"squares", 0}}, "/checkerboard/squares", "expected 1..100 squares"},
      {{{"size", {100, 100}}, {"squares", 101}}, "/checkerboard/squares", "at least 1 pixel wide"},
      {{{"size", {100, 100}}}, "/checkerboard", "squares"},
      {{{"squares", 4}}, "/checkerboard", "size"},
      {{{"size", {100, 100}}, {"squares", 4}, {"colour", "red"}}, "/checkerboard", "colour"},
      {json(7), "/checkerboard", ""},
  };
  for (const Case& c : cases) {
    INFO(c.checkerboard.dump());
    const std::string m = error_of(checkerboard_job(c.checkerboard));
    INFO(m);
    CHECK(contains(m, "job.json: " + c.field));
    CHECK(contains(m, c.message));
  }
  json both = checkerboard_job({{"size", {100, 100}}, {"squares", 4}});
  both["image"] = "source.png";
  const std::string m = error_of(both);
  CHECK(contains(m, "job.json: /checkerboard"));
  CHECK(contains(m, "not both"));
}
