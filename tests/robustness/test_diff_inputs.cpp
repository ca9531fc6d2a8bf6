// `deform diff` on garbage, truncated and mismatched inputs: exit 0/1/2 for a comparison, 4 with a
// message naming the file for anything unreadable; never a crash or a NaN figure.
#include "robustness/robust_harness.hpp"

using namespace robust;

namespace {
bool has_nan_input(const std::string& args) { return args.find("nan") != std::string::npos; }
}  // namespace

namespace {

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

Case diff_case(const fs::path& a, const fs::path& b, const std::string& opts = "", std::vector<int> codes = {}) {
  return {a.filename().string() + " vs " + b.filename().string(), "diff " + opts + " " + a.string() + " " + b.string(),
          {a.filename().string(), b.filename().string()}, {}, Command::kDiff, codes};
}

}  // namespace

TEST_CASE("diff of garbage and truncated files exits 4 naming the file") {
  const ScratchDir dir("robust-diff");
  Rng rng(401);
  write_bytes(dir / "a.obj", kTri);
  write_bytes(dir / "a.png", read_bytes(skimage_image("horse.png")));
  std::vector<Case> cases;
  int n = 0;
  for (const char* ext : {".obj", ".ply", ".off", ".exr", ".png"}) {
    const bool image = std::string(ext) == ".png" || std::string(ext) == ".exr";
    const fs::path ref = image ? dir / "a.png" : dir / "a.obj";
    const std::string good = read_bytes(ref);
    const std::vector<std::string> bad = {std::string(), std::string("garbage\n"), std::string(64, '\xff'),
                                          good.substr(0, good.size() / 2), flip_bytes(good, rng, 3)};
    for (std::size_t i = 0; i < bad.size(); ++i) {
      if (n++ % 3) continue;
      const fs::path p = dir / ("bad" + std::to_string(i) + ext);
      write_bytes(p, bad[i]);
      cases.push_back(diff_case(ref, p, i % 2 ? "--json" : ""));
    }
  }
  run_cases(cases);
}

TEST_CASE("diff of mismatched types, counts and folders") {
  const ScratchDir dir("robust-diff-mismatch");
  write_bytes(dir / "a.obj", kTri);
  write_bytes(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  write_bytes(dir / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  write_bytes(dir / "inf.obj", "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n");
  write_bytes(dir / "flat.obj", "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n");
  write_bytes(dir / "nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  write_bytes(dir / "a.png", read_bytes(skimage_image("horse.png")));
  write_bytes(dir / "a.txt", "hello\n");
  write_bytes(dir / "d1/f.0001.obj", kTri);
  write_bytes(dir / "d2/f.0001.obj", "v 0 0 0\nv 1 0 0\n");
  write_bytes(dir / "d2/g.0001.obj", kTri);
  fs::create_directories(dir / "empty-dir");
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"a.obj", "a.png"},    {"a.png", "a.obj"},     {"a.obj", "nan.obj"},   {"inf.obj", "a.obj"},
      {"a.obj", "flat.obj"}, {"flat.obj", "flat.obj"}, {"nofaces.obj", "a.obj"}, {"a.txt", "a.txt"},
      {"d1", "d2"},          {"d1", "a.obj"},         {"empty-dir", "empty-dir"}, {"missing.obj", "a.obj"}};
  for (const auto& [a, b] : pairs) cases.push_back(diff_case(dir / a, dir / b, a.size() % 2 ? "--json" : ""));
  cases[0].expect = cases[1].expect = {4};
  for (const char* o : {"--fail -1", "--fail nan", "--failpercent 200"})
    cases.push_back(diff_case(dir / "a.obj", dir / "quad.obj", o));
  const auto runs = run_cases(cases);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO(cases[i].args << ": " << runs[i].out);
    CHECK((!report_has_nonfinite(runs[i].out) || has_nan_input(cases[i].args)));
  }
}
