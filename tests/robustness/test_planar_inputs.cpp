// Corrupted inputs of planar jobs: PNG and EXR images truncated and flipped, cage OBJ and 2D mesh
// files seeded with bad numbers, degenerate cages and controls, and `export coords` indices.
#include "robustness/robust_harness.hpp"

#include <nlohmann/json.hpp>

#include "planar_job/planar_methods.hpp"

using namespace robust;
using nlohmann::json;

namespace {

const std::vector<std::string> kInputs = {"job.json", "img.png", "img.exr", "cage.obj", "mesh.obj", "horse.png"};

json square() { return json::array({{60, 60}, {200, 60}, {200, 200}, {60, 200}}); }

/// The horse at a coarse density and a small frame: one run takes a few tens of milliseconds.
json horse_job(const std::string& method = "cauchy-green") {
  json j = {{"kind", "planar"},
            {"image", skimage_image("horse.png")},
            {"method", method},
            {"cage", {{"points", square()}}},
            {"density", 24},
            {"supersamples", 1},
            {"output", {{"image", "out/h.####.exr"}, {"mesh", "out/h.####.obj"}, {"size", {80, 64}}}}};
  if (method == "p2p" || method == "mls") {
    j["controls"] = {{100, 100}, {150, 150}};
    j["keys"] = {{{"frame", 1}, {"controls", {{100, 100}, {150, 150}}}},
                 {{"frame", 2}, {"controls", {{110, 100}, {150, 170}}}}};
  } else if (method == "riemann") {  // a map onto a disk: no keys to move
    j["centre"] = {130, 130};
    j["refine"] = {{"mode", "uniform"}, {"pieces", 32}};
    j["keys"] = {{{"frame", 1}}};
  } else {
    j["keys"] = {{{"frame", 1}, {"cage", square()}},
                 {{"frame", 2}, {"cage", {{60, 60}, {220, 50}, {200, 200}, {60, 210}}}}};
    if (method == "conformal" || method == "harmonic") j["refine"] = {{"mode", "uniform"}, {"pieces", 32}};
  }
  return j;
}

Run run_job(const fs::path& dir, const json& j, const std::string& command = "run") {
  fs::remove_all(dir / "out");
  fs::remove_all(dir / "cache");
  write_bytes(dir / "job.json", j.dump(1));
  const Run r = run(command + " " + (dir / "job.json").string());
  check_run(r, Command::kJob, kInputs, dir / "out");
  return r;
}

void expect(const Run& r, std::initializer_list<int> codes) {
  INFO("deform " << r.args << "\n" << r.out);
  CHECK(std::find(codes.begin(), codes.end(), r.code) != codes.end());
}

/// A case in its own folder `base/NNN` with the job `j` and the files `files` ({name, bytes}).
void add(const fs::path& base, std::vector<Case>& cases, const std::string& what, const json& j,
         std::vector<std::pair<std::string, std::string>> files, std::vector<int> codes,
         const std::string& command = "run") {
  const fs::path dir = base / std::to_string(cases.size());
  fs::create_directories(dir);
  for (const auto& [name, bytes] : files) {
    if (name.back() == '/') fs::create_directories(dir / name);
    else write_bytes(dir / name, bytes);
  }
  write_bytes(dir / "job.json", j.dump(1));
  cases.push_back({what, command + " " + (dir / "job.json").string(), kInputs, dir / "out", Command::kJob, codes});
}

void corrupt_image(const fs::path& base, std::vector<Case>& cases, const std::string& name, const std::string& good,
                   std::uint64_t seed, int cuts, int flips) {
  Rng rng(seed);
  json j = horse_job();
  j["image"] = name;
  const auto offsets = cut_offsets(good.size(), rng, cuts);
  for (int i = 0; i < cuts; ++i) {
    const std::size_t at = offsets[rng.below(offsets.size())];
    add(base, cases, name + " cut at " + std::to_string(at), j, {{name, good.substr(0, at)}}, {});
  }
  for (int i = 0; i < flips; ++i)
    add(base, cases, name + " flipped", j, {{name, flip_bytes(good, rng, 1 + i % 5)}}, {});
}

}  // namespace

TEST_CASE("the small horse job runs clean for every planar method") {
  const ScratchDir base("robust-horse");
  std::vector<Case> cases;
  for (const std::string& m : deform::planar_method_names()) add(base, cases, m, horse_job(m), {}, {0});
  REQUIRE(cases.size() >= 4);
  run_cases(cases);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    INFO(cases[i].what);
    CHECK(fs::exists(cases[i].outdir / "h.0001.obj"));
  }
}

TEST_CASE("truncated and flipped PNG and EXR images, images that are not images") {
  const ScratchDir base("robust-images");
  // An EXR source: the warped frame of the small job itself.
  expect(run_job(base, horse_job()), {0});
  const std::string exr = read_bytes(base / "out/h.0001.exr");
  REQUIRE(exr.size() > 100);
  std::vector<Case> cases;
  corrupt_image(base, cases, "img.png", read_bytes(skimage_image("horse.png")), 101, 3, 2);
  corrupt_image(base, cases, "img.exr", exr, 102, 3, 2);
  json j = horse_job();
  j["image"] = "folder.png";
  add(base, cases, "a folder", j, {{"folder.png/", ""}}, {2});
  j["image"] = "img.png";
  add(base, cases, "a text file", j, {{"img.png", "not an image\n"}}, {2});
  add(base, cases, "an EXR named .png", j, {{"img.png", exr}}, {0, 2});
  run_cases(cases);
}

TEST_CASE("cage OBJ and 2D mesh files with bad numbers, truncated, CRLF") {
  const ScratchDir base("robust-cage-files");
  const std::string cage = "v 60 60 0\nv 200 60 0\nv 200 200 0\nv 60 200 0\nl 1 2 3 4 1\n";
  const std::string mesh = "v 100 100 0\nv 150 100 0\nv 100 150 0\nv 150 150 0\nf 1 2 3\nf 2 4 3\n";
  Rng rng(201);
  std::vector<Case> cases;
  for (int which = 0; which < 2; ++which) {
    const std::string name = which == 0 ? "cage.obj" : "mesh.obj";
    const std::string good = which == 0 ? cage : mesh;
    json j = horse_job();
    if (which == 0) j["cage"] = {{"obj", "cage.obj"}};
    else j["mesh"] = "mesh.obj";
    const auto files = [&](const std::string& bytes) {
      return std::vector<std::pair<std::string, std::string>>{{"cage.obj", which == 0 ? bytes : cage},
                                                              {"mesh.obj", which == 1 ? bytes : mesh}};
    };
    for (std::size_t at : {std::size_t(5), good.size() / 2, good.size() - 3})
      add(base, cases, name + " cut at " + std::to_string(at), j, files(good.substr(0, at)), {});
    for (int i = 0; i < 4; ++i) {
      const std::string tok = bad_tokens()[(i * 4 + which * 2) % bad_tokens().size()];
      add(base, cases, name + " token " + tok, j, files(replace_token(good, rng, tok)), {});
    }
    add(base, cases, name + " l line with nan", j, files(good + "l nan 1 2\n"), {});
    add(base, cases, name + (which ? " CRLF" : " CRLF and empty lines"), j,
        files(which ? to_crlf(good) : to_crlf(insert_empty_lines(good, rng, 4))), {0});
  }
  json j = horse_job();
  j["mesh"] = "mesh.obj";
  for (const char* m : {"v 100 100 1\nv 150 100 0\nv 100 150 0\nf 1 2 3\n", "v 100 100 0\nv 1500 100 0\nv 100 150 0\nf 1 2 3\n",
                        "v 100 100 0\nv 150 100 0\n", "v 100 100 0\nv 100 100 0\nv 100 100 0\nf 1 2 3\n",
                        "v 60 60 0\nv 200 60 0\nv 200 200 0\nf 1 2 3\n"})
    add(base, cases, std::string("2D mesh ") + m, j, {{"mesh.obj", m}}, {0, 2});
  run_cases(cases);
}

TEST_CASE("degenerate cages, targets and controls") {
  const ScratchDir base("robust-degenerate-cage");
  std::vector<Case> cases;
  auto with_cage = [](json pts, const std::string& method = "cauchy-green") {
    json j = horse_job(method);
    j["cage"]["points"] = pts;
    j["keys"] = {{{"frame", 1}, {"cage", pts}}};
    return j;
  };
  int m = 0;
  for (const json& pts : {json::array({{60, 60}, {100, 100}, {140, 140}, {180, 180}}),
                          json::array({{60, 60}, {200, 60}, {200, 60}, {60, 200}}),
                          json::array({{60, 60}, {60, 60}, {60, 60}}), json::array({{60, 60}, {200, 60}}),
                          json::array(), json::array({{60, 60}, {200, 60}, {60, 60}}),
                          json::array({{60, 60}, {200, 60}, {200, 200}, {60, 200}, {60, 60}}),
                          json::array({{60, 60}, {200, 60}, {200, 60.0000000001}, {60, 200}})})
    add(base, cases, "cage " + pts.dump(), with_cage(pts, ++m % 2 ? "cauchy-green" : "szego"), {}, {2});
  for (const char* method : {"cauchy-green", "szego"}) {
    json j = horse_job(method);
    j["keys"][1]["cage"] = {{100, 100}, {100, 100}, {100, 100}, {100, 100}};
    add(base, cases, std::string(method) + ": a target collapsed to a point", j, {}, {0, 2, 3});
    j["keys"][1]["cage"] = {{200, 200}, {60, 200}, {60, 60}, {200, 60}};
    add(base, cases, std::string(method) + ": a target turned inside out", j, {}, {0, 2, 3});
    j["keys"][1]["cage"] = {{1e15, 1e15}, {-1e15, 1e15}, {0, 0}, {1, 1}};
    add(base, cases, std::string(method) + ": a target at 1e15", j, {}, {0, 1, 2, 3});
    j["keys"][1]["cage"] = {{60, 60}, {200, 60}, {200, 200}};
    add(base, cases, std::string(method) + ": a target with another count", j, {}, {2});
  }
  // A target beyond the rasterizer's coordinate range failed inside the image warp, after the
  // frame's OBJ was written, and named no file.
  const std::size_t far_target = cases.size();
  {
    json j = horse_job("cauchy-green");
    j["keys"][1]["cage"][0] = {1e308, 1e308};
    add(base, cases, "a target vertex at 1e308", j, {}, {3});
  }
  // One cage vertex at x = 2^31: a long thin cage whose boundary alone needs 1e8 points.
  add(base, cases, "a cage vertex at 2^31", with_cage(json::array({{2147483648.0, 60}, {200, 60}, {200, 200}, {60, 200}})), {}, {2});
  m = 0;
  for (const json& c : {json::array({{60, 60}, {150, 150}}), json::array({{130, 60}, {150, 150}}),
                        json::array({{100, 100}, {100, 100}}), json::array({{100, 100}}),
                        json::array({{60, 60}, {200, 60}, {200, 200}, {60, 200}})}) {
    const char* method = ++m % 2 ? "p2p" : "mls";
    json j = horse_job(method);
    j["controls"] = c;
    j["keys"] = {{{"frame", 1}, {"controls", c}}};
    add(base, cases, std::string(method) + " controls " + c.dump(), j, {}, {0, 2});
    json k = c;
    for (auto& p : k) p = {120, 120};
    j["keys"].push_back({{"frame", 2}, {"controls", k}});
    add(base, cases, std::string(method) + " controls " + c.dump() + " collapsed", j, {}, {0, 2, 3});
  }
  // Extreme parameters: MLS weights |d|^(-2 alpha) once overflowed to 0/0 (NaN frames) for alpha 300.
  for (const double alpha : {1e308, 300.0, 1e-300}) {
    json j = horse_job("mls");
    j["controls"] = {{100, 100}, {150, 150}, {120, 180}};
    j["keys"] = {{{"frame", 1}, {"controls", j["controls"]}}, {{"frame", 2}, {"controls", {{110, 100}, {150, 170}, {120, 180}}}}};
    j["alpha"] = alpha;
    add(base, cases, "mls alpha " + std::to_string(alpha), j, {}, {0});
  }
  for (const double lambda : {1e308, 0.0}) {
    json j = horse_job("p2p");
    j["lambda"] = lambda;
    add(base, cases, "p2p lambda " + std::to_string(lambda), j, {}, {0, 2});
  }
  {
    json j = horse_job("szego");
    j["density"] = 1e308;
    j["output"]["size"] = {1, 1};
    add(base, cases, "density 1e308, a 1 x 1 frame", j, {}, {0, 2});
  }
  json pts = json::array();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979 * i / n;
    pts.push_back({130 + 60 * std::cos(a), 130 + 60 * std::sin(a)});
  }
  json big = with_cage(pts);
  big["density"] = 60;
  // Refused by the memory estimate (it once passed it and was killed for memory; the vertex-pair
  // checks of make_cage took 7 s at 20,000 vertices): its derivative samples and method matrices,
  // held whole, need 13 GB, more than half of 16 GB (given, so that the case does not depend on the
  // machine's memory). K itself would be evaluated in blocks.
  add(base, cases, "a cage of 20000 points", big, {}, {2}, "--max-memory 16G run");
  // and a --max-memory that is no size is a usage error
  add(base, cases, "--max-memory 12Q", horse_job(), {}, {2}, "--max-memory 12Q run");
  add(base, cases, "a cage around the whole image", with_cage(json::array({{-10, -10}, {500, -10}, {500, 500}, {-10, 500}})), {}, {0, 2});
  run_cases(cases);
  CHECK(fs::exists(cases[far_target].outdir / "h.0001.obj"));
  CHECK_FALSE(fs::exists(cases[far_target].outdir / "h.0002.obj"));  // no half-written frame
  CHECK_FALSE(fs::exists(cases[far_target].outdir / "h.0002.exr"));
}

TEST_CASE("export coords with out-of-range function indices, export of a planar job's weights") {
  const ScratchDir dir("robust-export");
  write_bytes(dir / "job.json", horse_job().dump());
  const std::string job = (dir / "job.json").string();
  std::vector<Case> cases;
  for (const char* f : {"-1", "4", "3", "2147483647", "-2147483648", "99999999999", "x"}) {
    const fs::path out = dir / ("out-" + std::to_string(cases.size()));
    fs::create_directories(out);
    const std::string s = f;
    cases.push_back({std::string("--function ") + f,  // 0..3: the cage's 4 vertices
                     "export coords " + job + " --function " + f + " --resolution 32 -o " + (out / "k.exr").string(),
                     kInputs, out, Command::kJob, s == "3" ? std::vector<int>{0} : std::vector<int>{2}});
  }
  for (const char* what : {"weights", "anchors"})
    cases.push_back({what, std::string("export ") + what + " " + job + " -o " + (dir / "w.dmat").string(), kInputs, {}});
  run_cases(cases);
}
