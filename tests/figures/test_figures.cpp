// The reference jobs of configs/figures/ (docs/FIGURES.md): one job per figure of the thesis, each
// run into a folder of its own and held by `deform diff` to the baseline committed under
// data/baselines/<job>/ (made by scripts/update_baselines.sh) within the tolerance stated below; the
// figures' own claims (fold counts, one-to-one maps) are checked on the run's report. Each job is run
// once per process (figure_run) and its folder removed at the end unless a check failed.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>  // getpid
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "mesh/mesh_io.hpp"
#include "support/configs.hpp"
#include "support/run_deform.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using deform_test::CliResult;
using deform_test::figure_jobs;
using deform_test::kConfigsDir;
using deform_test::read_json;
using deform_test::relocated_config;
using deform_test::run_deform;
using deform_test::write_config_copy;

namespace {

const fs::path kBaselines = fs::path(DEFORM_DATA) / "baselines";

/// The tolerance a reference job's outputs are held to (deform diff's idiff-style options). Planar
/// jobs: vertices in pixels, pixel values in [0, 1]; FAIL when more than 0.5% of the vertices or
/// pixels are off by more than 0.02 (px or value), or any by more than 0.25. A pixel is a 4 x 4
/// supersampled coverage, so a compiler's last-bit change that moves one triangle edge across one
/// sample changes it by 1/16 of the checkerboard's contrast (< 0.06), below the hard limit; a
/// changed parameter moves the squares' edges by pixels. Skeletal jobs (mesh units; the wave strip
/// is 10 long): 0.002 on 0.5% of the vertices, 0.02 on any. Every difference above a tenth of
/// `fail` is a warning.
struct Tolerance {
  double fail, failpercent, hardfail, warn;
};

Tolerance tolerance_of(const nlohmann::json& job) {
  if (job.value("kind", "") == "skeletal") return {0.002, 0.5, 0.02, 0.0002};
  return {0.02, 0.5, 0.25, 0.002};
}

std::string diff_options(const Tolerance& t) {
  std::ostringstream s;
  s << "--fail " << t.fail << " --failpercent " << t.failpercent << " --hardfail " << t.hardfail << " --warn " << t.warn;
  return s.str();
}

/// Where `deform diff` writes the difference images of a failed comparison.
fs::path diff_image_dir(const fs::path& out) { return out.parent_path() / "diff-images"; }

/// The `deform diff` arguments comparing a run's folder with its baseline.
std::string diff_args(const fs::path& baseline, const fs::path& out, const Tolerance& t, bool json) {
  return "diff " + diff_options(t) + (json ? " --json " : " ") + baseline.string() + " " + out.string();
}

/// One run of a reference job: its folder, report and the diff against the baseline.
struct FigureRun {
  std::string stem;
  fs::path dir;           ///< outputs (STEM.####.EXT, STEM.json), the job copy, the cache
  nlohmann::json report;  ///< the run's report.json
  CliResult diff;         ///< `deform diff BASELINE DIR` with the job's tolerance
  bool keep = false;      ///< its diff failed: the folder stays for a look
};

/// Run `job` (a reference job's JSON, from relocated_config, perhaps changed) as STEM into a fresh
/// folder TMPDIR/deform-test-figures-TAG-PID (the process id: two checkouts' suites may run at once)
/// and diff it against data/baselines/STEM.
FigureRun run_figure(const std::string& stem, const nlohmann::json& job, const nlohmann::json& output, const std::string& tag) {
  FigureRun r;
  r.stem = stem;
  r.dir = deform_test::fresh_dir("figures-" + tag + "-" + std::to_string(getpid()));
  const std::string path = write_config_copy(job, output, r.dir / "out", stem);
  const CliResult run = run_deform("-q --cache " + (r.dir / "cache").string() + " run " + path);
  INFO(stem << ": " << run.out);
  REQUIRE(run.code == 0);
  r.report = read_json(r.dir / "out" / (stem + ".json"));
  r.diff = run_deform(diff_args(kBaselines / stem, r.dir / "out", tolerance_of(job), false));
  // A drift gets its pictures (difference EXRs, coloured PLY and PNG per mesh), beside the outputs so
  // that the diff itself never sees them; a passing run spends nothing on them.
  if (r.diff.code != 0)
    run_deform(diff_args(kBaselines / stem, r.dir / "out", tolerance_of(job), false) + " --image " +
               diff_image_dir(r.dir / "out").string());
  return r;
}

/// The memoized run of each reference job, its folder removed at exit unless kept.
struct FigureRuns {
  std::map<std::string, FigureRun> runs;
  ~FigureRuns() {
    for (auto& [stem, r] : runs) {
      std::error_code ec;
      if (r.keep) std::fprintf(stderr, "kept %s\n", r.dir.string().c_str());
      else fs::remove_all(r.dir, ec);
    }
  }
};

FigureRuns& figure_runs() {
  static FigureRuns runs;
  return runs;
}

/// The run of configs/figures/STEM.json, made on first use.
FigureRun& figure_run(const std::string& stem) {
  auto& runs = figure_runs().runs;
  auto it = runs.find(stem);
  if (it != runs.end()) return it->second;
  const fs::path config = kConfigsDir / "figures" / (stem + ".json");
  FigureRun r = run_figure(stem, relocated_config(config), read_json(config)["output"], stem);
  return runs.emplace(stem, std::move(r)).first->second;
}

/// What a failed diff of `r` says: the command, deform diff's lines, where to look.
std::string drift_message(const FigureRun& r) {
  const fs::path out = r.dir / "out";
  return r.stem + ": the outputs drifted from data/baselines/" + r.stem + " beyond the tolerance (deform " +
         diff_args(kBaselines / r.stem, out, tolerance_of(read_json(kConfigsDir / "figures" / (r.stem + ".json"))), false) +
         "):\n" + r.diff.out + "outputs kept in " + out.string() + "; difference images in " +
         diff_image_dir(out).string() + "; if the change is intended: bash scripts/update_baselines.sh (docs/FIGURES.md)";
}

/// The per-file verdicts of `deform diff --json` (file name -> "pass" / "warn" / "fail" / ...).
std::map<std::string, std::string> file_verdicts(const std::string& json) {
  std::map<std::string, std::string> v;
  const nlohmann::json report = nlohmann::json::parse(json);  // held: a range over a temporary's member dangles
  for (const auto& f : report["files"]) v[f["name"].get<std::string>()] = f["verdict"].get<std::string>();
  return v;
}

/// The last frame's quality figures of a run's report.
const nlohmann::json& last_quality(const FigureRun& r) { return r.report["frames"].back()["quality"]; }

/// Move vertex 0 of the OBJ or PLY mesh `path` (written by deform) by `dx` along x, in place: its x
/// is the first number of the first `v` line (OBJ), or the first double after the header (deform's
/// binary PLY, mesh/obj_writer.hpp).
void displace_first_vertex(const fs::path& path, double dx) {
  std::string bytes = deform::read_file_bytes(path.string());
  if (path.extension() == ".obj") {
    const size_t line = bytes.rfind("v ", 0) == 0 ? 0 : bytes.find("\nv ");
    REQUIRE(line != std::string::npos);
    const size_t x = bytes.find(' ', line + 1) + 1, end = bytes.find(' ', x);
    const double moved = std::stod(bytes.substr(x, end - x)) + dx;
    bytes.replace(x, end - x, std::to_string(moved));
  } else {
    REQUIRE(bytes.find("format binary_little_endian 1.0\n") != std::string::npos);
    REQUIRE(bytes.find("property double x") != std::string::npos);
    const size_t body = bytes.find("end_header\n") + 11;
    double value;
    std::memcpy(&value, bytes.data() + body, sizeof value);
    value += dx;
    std::memcpy(bytes.data() + body, &value, sizeof value);
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::vector<std::string> figure_stems() {
  std::vector<std::string> stems;
  for (const fs::path& config : figure_jobs()) stems.push_back(config.stem().string());
  return stems;
}

}  // namespace

// Every reference job is a config like those of configs/ (it validates against configs/schema.json
// and with `deform validate`), writes its outputs under the names of its baseline's files
// (STEM.####.EXT, report STEM.json, as scripts/update_baselines.sh copies them), and has a baseline
// with its provenance; all baselines together stay under 2 MB.
TEST_CASE("every reference job validates, names its outputs as its baseline's files, and has a baseline") {
  const std::vector<fs::path> jobs = figure_jobs();
  REQUIRE(jobs.size() >= 10);
  std::string all;
  for (const auto& j : jobs) all += " " + j.string();
  const std::string py = "/usr/bin/python3 -c \"import json,sys,jsonschema; s=json.load(open(sys.argv[1])); "
                         "[jsonschema.validate(json.load(open(f)), s) for f in sys.argv[2:]]\" " +
                         (kConfigsDir / "schema.json").string();
  CHECK(std::system((py + all).c_str()) == 0);
  std::uintmax_t bytes = 0;
  for (const fs::path& config : jobs) {
    const std::string stem = config.stem().string();
    INFO(config.string());
    const CliResult v = run_deform("validate " + config.string());
    INFO(v.out);
    CHECK(v.code == 0);
    const nlohmann::json output = read_json(config)["output"];
    for (const char* kind : {"mesh", "image"})
      if (output.contains(kind)) CHECK(fs::path(output[kind].get<std::string>()).stem().string() == stem + ".####");
    CHECK(fs::path(output["report"].get<std::string>()).filename().string() == stem + ".json");
    const fs::path baseline = kBaselines / stem;
    REQUIRE(fs::is_directory(baseline));
    CHECK(fs::is_regular_file(baseline / "PROVENANCE"));
    int files = 0;
    for (const auto& e : fs::directory_iterator(baseline)) {
      bytes += fs::file_size(e.path());
      files += e.path().filename() != "PROVENANCE";
    }
    CHECK(files >= 1);
  }
  WARN("baselines: " << bytes << " bytes in all");
  CHECK(bytes < 2u * 1024 * 1024);
}

// The regression check proper: each job's outputs against its baseline, within its tolerance; and
// that tolerance catches a change: one vertex of one output frame moved by four times the hard
// limit fails the same diff.
TEST_CASE("every reference job reproduces its baseline within its tolerance, and a moved vertex fails it") {
  for (const std::string& stem : figure_stems()) {
    FigureRun& r = figure_run(stem);
    r.keep = r.diff.code > 1;  // 1: a warning, differences above a tenth of the tolerance
    if (r.keep) FAIL_CHECK(drift_message(r));
    if (r.diff.code == 1) WARN(stem << ": within the tolerance, with warnings:\n" << r.diff.out);
    // A copy of the outputs with one vertex moved.
    const fs::path moved = r.dir / "moved";
    fs::remove_all(moved);
    fs::copy(r.dir / "out", moved);
    fs::path mesh;
    for (const auto& e : fs::directory_iterator(moved))
      if ((e.path().extension() == ".obj" || e.path().extension() == ".ply") && (mesh.empty() || e.path() < mesh)) mesh = e.path();
    REQUIRE(!mesh.empty());
    const Tolerance t = tolerance_of(read_json(kConfigsDir / "figures" / (stem + ".json")));
    displace_first_vertex(mesh, 4 * t.hardfail);
    const CliResult d = run_deform(diff_args(kBaselines / stem, moved, t, true));
    INFO(d.out);
    REQUIRE(d.code == 2);
    CHECK(file_verdicts(d.out).at(mesh.filename().string()) == "fail");
  }
}

// Figure 4.2's caption: harmonic coordinates "spill" outside the target cage (the image folds over
// itself: hundreds of triangles). The holomorphic Cauchy-Green and Szegő maps keep orientation wherever
// f' != 0, so they fold at most the few triangles at a zero of f' (a dozen around each: the caption's
// "the derivative vanishes at a point inside the loop"), and their boundary image "has changed
// [winding number] from 2π to 4π": it crosses itself. The conformal map of exact angle prescription
// is "bijective ... without any foldovers": no fold and a simple boundary image (a map of the cage
// interior is one-to-one exactly when its boundary image is a simple curve). The bounds are those
// statements, not counts of a run.
TEST_CASE("Figure 4.2: the harmonic map spills (hundreds of folds), Cauchy-Green and Szegő fold a few and wind twice, the conformal map is one-to-one") {
  std::map<std::string, int> folds, crossings;
  for (const char* m : {"harmonic", "cauchy-green", "szego", "conformal"}) {
    const FigureRun& r = figure_run(std::string("fig-4-2-") + m);
    const nlohmann::json& q = last_quality(r);
    folds[m] = q["folds"].get<int>();
    crossings[m] = q["boundary_crossings"].get<int>();
    WARN("Figure 4.2 " << m << ": " << folds[m] << " folds, " << crossings[m] << " boundary crossings");
  }
  CHECK(folds["harmonic"] >= 100);
  for (const char* m : {"cauchy-green", "szego"}) {
    INFO(m);
    CHECK(folds[m] <= 12);
    CHECK(crossings[m] >= 1);
  }
  CHECK(folds["conformal"] == 0);
  CHECK(crossings["conformal"] == 0);
}

namespace {
/// The triangles of `rest` (frame 1) whose orientation `posed` (a later frame, same faces) reverses.
std::vector<Eigen::Index> folded_faces(const deform::TriMesh& rest, const deform::TriMesh& posed) {
  auto area = [](const Eigen::MatrixXd& V, const Eigen::RowVector3i& f) {
    const Eigen::Vector2d a = V.row(f[1]).head<2>() - V.row(f[0]).head<2>(), b = V.row(f[2]).head<2>() - V.row(f[0]).head<2>();
    return a.x() * b.y() - a.y() * b.x();
  };
  std::vector<Eigen::Index> folded;
  for (Eigen::Index i = 0; i < rest.F.rows(); ++i)
    if (area(rest.V, rest.F.row(i)) * area(posed.V, posed.F.row(i)) <= 0) folded.push_back(i);
  return folded;
}
}  // namespace

// Figure 4.8: the target is a square, convex, so the exact harmonic map with a boundary homeomorphism
// onto it is one-to-one (Radó-Kneser-Choquet). Its triangulation may fold only where the map is
// singular: the L's corners (160, 100) and (100, 160), 90 degrees, lie on the square's sides, so the
// map opens them to 180 and flattens the one triangle spanning each (its orientation is then the
// discretisation's). Every folded triangle lies within two triangle sizes of one of them, and the
// report's count agrees with the meshes'. The two bases approximate the same map: fewer than 1% of
// the vertices differ by more than 1 px between them (a second method as the oracle).
TEST_CASE("Figure 4.8: the L-shape onto a square folds only at the corners it opens flat, with either basis, and the two bases agree") {
  const FigureRun& u = figure_run("fig-4-8-uniform");
  const FigureRun& g = figure_run("fig-4-8-graded");
  deform::MeshReadOptions raw;
  raw.check = false;  // a folded triangle may be flat
  for (const FigureRun* r : {&u, &g}) {
    const std::string frame = (r->dir / "out" / r->stem).string();
    const deform::TriMesh rest = deform::read_mesh(frame + ".0001.ply", raw), square = deform::read_mesh(frame + ".0002.ply", raw);
    REQUIRE(rest.F == square.F);
    const auto folded = folded_faces(rest, square);
    CHECK(r->report["frames"][1]["quality"]["folds"].get<size_t>() == folded.size());
    const double near = 2 * read_json(kConfigsDir / "figures" / (r->stem + ".json"))["density"].get<double>();
    for (Eigen::Index f : folded) {
      const Eigen::Vector2d c = (rest.V.row(rest.F(f, 0)) + rest.V.row(rest.F(f, 1)) + rest.V.row(rest.F(f, 2))).head<2>() / 3;
      INFO(r->stem << ": folded triangle " << f << " at (" << c.x() << ", " << c.y() << ")");
      CHECK(std::min((c - Eigen::Vector2d(160, 100)).norm(), (c - Eigen::Vector2d(100, 160)).norm()) < near);
    }
    WARN(r->stem << ": " << folded.size() << " folded triangles of " << rest.F.rows());
  }
  const CliResult d = run_deform("diff --fail 1 --failpercent 1 --warn 1 --warnpercent 1 " +
                                 (u.dir / "out" / "fig-4-8-uniform.0002.ply").string() + " " +
                                 (g.dir / "out" / "fig-4-8-graded.0002.ply").string());
  INFO(d.out);
  CHECK(d.code == 0);
}

// A change to a method's parameter shows in the diff: Figure 4.7's frame 2 relaxes every edge (tension
// 0); relaxing its first edge less (tension 0.25) changes that frame's mesh and image beyond the
// tolerance, and only that frame's (its keys are step keys: frames 1, 3 and 4 hold other keys).
TEST_CASE("Figure 4.7 with one edge's tension changed fails the diff on that frame's outputs only") {
  const fs::path config = kConfigsDir / "figures" / "fig-4-7-tension.json";
  nlohmann::json job = relocated_config(config);
  REQUIRE(job["keys"][1]["frame"] == 2);
  REQUIRE(job["keys"][1]["tension"][0] == 0);
  job["keys"][1]["tension"][0] = 0.25;
  FigureRun r = run_figure("fig-4-7-tension", job, read_json(config)["output"], "fig-4-7-perturbed");
  const CliResult d = run_deform(diff_args(kBaselines / r.stem, r.dir / "out", tolerance_of(job), true));
  INFO(d.out);
  CHECK(d.code == 2);
  const auto verdicts = file_verdicts(d.out);
  CHECK(verdicts.at("fig-4-7-tension.0002.ply") == "fail");
  CHECK(verdicts.at("fig-4-7-tension.0002.exr") == "fail");
  for (const char* f : {"fig-4-7-tension.0001.ply", "fig-4-7-tension.0003.ply", "fig-4-7-tension.0004.ply",
                        "fig-4-7-tension.0001.exr", "fig-4-7-tension.0003.exr", "fig-4-7-tension.0004.exr"}) {
    INFO(f);
    CHECK(verdicts.at(f) == "pass");
  }
  // The message a drifted job gives names the diff, its lines, and where its outputs and images are.
  const std::string m = drift_message(r);
  CHECK(deform_test::has(m, "data/baselines/fig-4-7-tension"));
  CHECK(deform_test::has(m, diff_image_dir(r.dir / "out").string()));
  CHECK(deform_test::has(m, "scripts/update_baselines.sh"));
  // ... and the pictures are there: the drifted frame's difference image, and its mesh's PLY and PNG.
  const fs::path images = diff_image_dir(r.dir / "out");
  CHECK(fs::is_regular_file(images / "fig-4-7-tension.0002.exr.diff.exr"));
  CHECK(fs::is_regular_file(images / "fig-4-7-tension.0002.ply.diff.ply"));
  CHECK(fs::is_regular_file(images / "fig-4-7-tension.0002.ply.diff.png"));
  std::error_code ec;
  fs::remove_all(r.dir, ec);
}
