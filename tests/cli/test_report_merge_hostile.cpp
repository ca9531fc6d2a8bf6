// `deform report merge` on hostile reports (issue 17): each is refused with exit 2 naming the file
// (and the JSON path), never a crash or an "internal error"; no frame is taken for another, and a
// failed frame survives the merge.
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_deform.hpp"
#include "core/atomic_file.hpp"

namespace fs = std::filesystem;
using deform_test::fresh_dir;
using deform_test::CliResult;
using deform_test::run_deform;
using deform_test::has;
using nlohmann::json;

namespace {
std::string put(const fs::path& dir, const std::string& name, const std::string& text) {
  const std::string path = (dir / name).string();
  deform::write_text_atomic(path, text);
  return path;
}
std::string report(const json& frames, const json& extra = json::object()) {
  json r{{"tool", "deform 1"}, {"job", "/jobs/shot.json"}, {"kind", "skeletal"}, {"frames", frames}};
  r.update(extra);
  return r.dump();
}
}  // namespace

TEST_CASE("report merge refuses hostile reports with exit 2, naming the file and the field") {
  const fs::path dir = fresh_dir("cli-merge-hostile");
  const std::string out = (dir / "merged.json").string();
  // A 300,000-deep array inside a frame entry: a stack overflow (SIGSEGV) before.
  const std::string deep = put(dir, "deep.json", "{\"job\": \"/jobs/shot.json\", \"frames\": [{\"frame\": 1, \"x\": " +
                                                     std::string(300000, '[') + std::string(300000, ']') + "}]}");
  const CliResult d = run_deform("report merge -o " + out + " " + deep);
  CHECK(d.code == 2);
  CHECK(has(d.out, deep + ": nests arrays or objects deeper than"));
  struct Case {
    const char* name;
    std::string text, message;
  };
  const std::vector<Case> cases = {
      {"tool.json", report(json::array(), {{"tool", 5}}), "/tool: must be a string, not number"},
      {"kind.json", report(json::array(), {{"kind", json::array()}}), "/kind: must be a string, not array"},
      {"skipped.json", report({{{"frame", 3}, {"skipped", "yes"}}}), "/frames/0/skipped: must be true or false, not string"},
      {"error.json", report({{{"frame", 3}, {"error", 7}}}), "/frames/0/error: must be a string, not number"},
      {"big.json", report({{{"frame", 2}}, {{"frame", 4294967297LL}}}),
       "/frames/1/frame: 4294967297 is not a frame number (outside int)"},
      {"negative.json", report({{{"frame", -4294967295LL}}}), "/frames/0/frame: -4294967295 is not a frame number"},
  };
  for (const Case& c : cases) {
    const std::string file = put(dir, c.name, c.text);
    const CliResult r = run_deform("report merge -o " + out + " " + file);
    INFO(c.name << ": " << r.out);
    CHECK(r.code == 2);
    CHECK(has(r.out, file + ": " + c.message));
    CHECK_FALSE(has(r.out, "internal error"));
  }
  // A folder given as a report.
  fs::create_directories(dir / "chunks");
  const CliResult folder = run_deform("report merge -o " + out + " " + (dir / "chunks").string());
  CHECK(folder.code == 2);
  CHECK(has(folder.out, (dir / "chunks").string() + ": is a folder, not a file"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("report merge: frame 4294967297 is not frame 1, and a failed frame survives the merge") {
  const fs::path dir = fresh_dir("cli-merge-failed");
  const std::string out = (dir / "merged.json").string();
  const std::string failed = put(dir, "a.json", report({{{"frame", 1}, {"error", "cannot read pose 1"}}, {{"frame", 2}}}));
  // Frame 4294967297 would wrap to frame 1 and its "solved" entry would hide the failure.
  const std::string wraps = put(dir, "b.json", report({{{"frame", 4294967297LL}, {"x", 1}}}));
  CHECK(run_deform("report merge -o " + out + " " + failed + " " + wraps).code == 2);
  CHECK_FALSE(fs::exists(out));
  // With a retry that only skipped it, the failure is what the merged report keeps.
  const std::string skipped = put(dir, "c.json", report({{{"frame", 1}, {"skipped", true}}, {{"frame", 2}, {"skipped", true}}}));
  const CliResult m = run_deform("report merge -o " + out + " " + skipped + " " + failed);
  REQUIRE(m.code == 0);
  const json merged = json::parse(deform::read_file_bytes(out));
  REQUIRE(merged["frames"].size() == 2);
  CHECK(merged["frames"][0]["frame"] == 1);
  CHECK(merged["frames"][0]["error"] == "cannot read pose 1");
  CHECK(merged["summary"]["failed"] == 1);
  CHECK(merged["summary"]["written"] == 1);
  CHECK(merged["summary"]["skipped"] == 0);
}
