// Issue 17: a cache entry is trusted by its key, not by its file name. An entry of another job's key
// (same stage, valid checksum, often the same shapes) copied over this job's file, or one of a stale
// revision, is recomputed with a warning naming the file, and the frames are those of a clean run.
// And the anchors stage's key holds everything its compute reads: two context jobs that differ only
// in the pin mode, the root bone or a joint, sharing one cache folder, give their own frames.
// Stages with entries (lib/stage_cache/stage_revisions.hpp): skeletal-fields, skeletal-poisson,
// skeletal-anchors, planar-coordinates (every planar method, chapter 4's included: their refined
// cages and factored systems are part of that entry).
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <complex>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/blob.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/write_mesh.hpp"
#include "pipeline/pipeline_fixtures.hpp"
#include "pipeline/run_job.hpp"
#include "stage_cache/stage_revisions.hpp"

using namespace deform;
using nlohmann::json;
namespace fs = std::filesystem;
using deform_test::fresh_dir;
using deform_test::kCyl;
using deform_test::write_and_load;

namespace {

/// stderr of a stretch of the test, captured in a file (the cache's warnings go to stderr).
class StderrCapture {
 public:
  explicit StderrCapture(const fs::path& file) : file_(file.string()) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    ::close(fd);
  }
  std::string finish() {
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    return read_file_bytes(file_);
  }

 private:
  std::string file_;
  int saved_ = -1;
};

json cylinder_job(const std::string& method = "poisson") {
  return {{"kind", "skeletal"}, {"rest", kCyl + "/rest.obj"}, {"skeleton", kCyl + "/skeleton.tgf"},
          {"handles", kCyl + "/handles.dmat"},
          {"poses", {{"keys", {{{"frame", 1}, {"bones", {{"0", {0, 0, 30}}}}}, {{"frame", 2}, {"bones", {{"0", {0, 40, 90}}}}}}}}},
          {"method", method}, {"root", 1}, {"cache", "cache"}, {"output", {{"mesh", "out/f.####.obj"}}}};
}

/// The cylinder's rest mesh stretched along x, written to DIR/rest-x.obj: another key for every
/// skeletal stage, the same shapes for every entry.
std::string stretched_rest(const fs::path& dir) {
  TriMesh m = read_mesh(kCyl + "/rest.obj");
  m.V.col(0) *= 1.1;
  const std::string p = (dir / "rest-x.obj").string();
  write_mesh(p, m.V, m.F);
  return p;
}

/// A context job on the cylinder whose one example is the Poisson solve at a bent pose with a
/// bulge (written to DIR/example.obj once).
json context_job(const fs::path& data) {
  const fs::path example = data / "example.obj";
  if (!fs::exists(example)) {
    const fs::path dir = data / "make-example";
    fs::create_directories(dir);
    json j = cylinder_job();
    j["poses"] = {{"keys", {{{"frame", 1}, {"bones", {{"0", {0, 0, 60}}}}}}}};
    const Job job = write_and_load(dir, j);
    REQUIRE(run_job(job, {}).frames_written == 1);
    TriMesh m = read_mesh((dir / "out/f.0001.obj").string());
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) m.V.row(v) *= 1.0 + 0.05 * std::max(0.0, m.V(v, 2));  // a bulge
    write_mesh(example.string(), m.V, m.F);
  }
  json j = cylinder_job("context");
  j["examples"] = {{{"mesh", example.string()}, {"pose", {{0, 0, 60}, {0, 0, 0}}}}};
  j["anchors"] = {{"count", 60}};
  return j;
}

json planar_job(const std::string& method) {
  json cage = json::array(), target = json::array();
  const std::complex<double> a(0.8, 0.35), b(12.5, -4.0);
  for (std::complex<double> z : {std::complex<double>(10, 10), {10, 90}, {40, 90}, {40, 40}, {90, 40}, {90, 10}}) {
    cage.push_back({z.real(), z.imag()});
    const auto w = a * z + b + std::complex<double>(3 * z.imag() / 90, 0);
    target.push_back({w.real(), w.imag()});
  }
  json j = {{"kind", "planar"}, {"method", method}, {"cage", {{"points", cage}}}, {"density", 6.0},
            {"keys", {{{"frame", 1}, {"cage", cage}}, {{"frame", 2}, {"cage", target}}}},
            {"cache", "cache"}, {"output", {{"mesh", "out/f.####.obj"}}}};
  if (method == "conformal" || method == "harmonic" || method == "riemann") j["refine"] = {{"mode", "uniform"}, {"pieces", 24}};
  if (method == "riemann") {
    j["centre"] = {25, 25};
    j["keys"] = {{{"frame", 1}}, {{"frame", 2}}};
  }
  if (method == "p2p") {
    j["controls"] = {{20, 20}, {20, 80}, {80, 20}};
    j["keys"] = {{{"frame", 1}, {"controls", {{20, 20}, {20, 80}, {80, 20}}}},
                 {{"frame", 2}, {"controls", {{22, 20}, {15, 85}, {80, 25}}}}};
  }
  return j;
}

/// Every frame file of a run, by name.
std::map<std::string, std::string> frames(const fs::path& dir) {
  std::map<std::string, std::string> f;
  for (const auto& e : fs::directory_iterator(dir / "out")) f[e.path().filename().string()] = read_file_bytes(e.path().string());
  return f;
}

/// The one cache file of `stage` in DIR/cache.
fs::path entry_of(const fs::path& dir, const std::string& stage) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "cache"))
    if (e.path().extension() == ".deformcache" && e.path().filename().string().rfind(stage + "-", 0) == 0)
      files.push_back(e.path());
  REQUIRE(files.size() == 1);
  return files[0];
}

/// Reruns the job of DIR after its entry of `stage` was replaced: the entry is reported naming its
/// file and recomputed (the other stages hit), and the frames are the clean run's.
void check_rerun(const fs::path& dir, const Job& job, const std::string& stage, int stages,
                 const std::map<std::string, std::string>& clean) {
  const fs::path entry = entry_of(dir, stage);
  fs::remove_all(dir / "out");
  StderrCapture err(dir / "stderr.txt");
  const RunSummary s = run_job(job, {});
  const std::string said = err.finish();
  INFO(said);
  CHECK(s.exit_code() == kExitOk);
  CHECK(s.cache.other_key == 1);
  CHECK(s.cache.mismatched == 1);
  CHECK(s.cache.hits == stages - 1);
  CHECK(said.find("cache file " + entry.string() + " is not this job's entry") != std::string::npos);
  CHECK(frames(dir) == clean);
  // Replaced by this job's entry: a plain hit next time.
  const RunSummary again = run_job(job, {});
  CHECK(again.cache.hits == stages);
  CHECK(again.cache.mismatched == 0);
}

/// Job A cold, then (1) B's entry of `stage` copied over A's, (2) A's own entry with its record's
/// revision one below the stage's: each rerun of A recomputes and gives A's clean frames.
void check_stage(const json& a, const json& b, const std::string& stage, int revision) {
  const fs::path dir_a = fresh_dir("entry-keys-a"), dir_b = fresh_dir("entry-keys-b");
  const Job job_a = write_and_load(dir_a, a);
  const RunSummary cold = run_job(job_a, {});
  REQUIRE(cold.exit_code() == kExitOk);
  const int stages = cold.cache.misses;
  const auto clean = frames(dir_a);
  REQUIRE(run_job(write_and_load(dir_b, b), {}).exit_code() == kExitOk);
  const fs::path mine = entry_of(dir_a, stage), theirs = entry_of(dir_b, stage);
  REQUIRE(mine.filename() != theirs.filename());  // another key
  SECTION("an entry of another job's key copied over this job's file") {
    fs::copy_file(theirs, mine, fs::copy_options::overwrite_existing);
    check_rerun(dir_a, job_a, stage, stages, clean);
  }
  SECTION("an entry of a stale revision") {
    Blob blob;
    REQUIRE(blob.deserialize(read_file_bytes(mine.string())));
    std::string record = blob.key();
    const std::string tag = "revision: " + std::to_string(revision) + "\n";
    REQUIRE(record.find(tag) != std::string::npos);
    record.replace(record.find(tag), tag.size(), "revision: " + std::to_string(revision - 1) + "\n");
    blob.set_key(record);
    write_text_atomic(mine.string(), blob.serialize());
    check_rerun(dir_a, job_a, stage, stages, clean);
  }
}

}  // namespace

TEST_CASE("skeletal-fields: an entry of another key or a stale revision is recomputed") {
  const fs::path data = fresh_dir("entry-keys-data");
  json b = cylinder_job();
  b["rest"] = stretched_rest(data);
  check_stage(cylinder_job(), b, kSkeletalFieldsStage.name, kSkeletalFieldsStage.revision);
}

TEST_CASE("skeletal-poisson: an entry of another key or a stale revision is recomputed") {
  const fs::path data = fresh_dir("entry-keys-data");
  json b = cylinder_job();
  b["rest"] = stretched_rest(data);
  check_stage(cylinder_job(), b, kSkeletalPoissonStage.name, kSkeletalPoissonStage.revision);
}

TEST_CASE("skeletal-anchors: an entry of another key or a stale revision is recomputed") {
  const fs::path data = deform_test::test_tmp_dir("entry-keys-context");
  fs::create_directories(data);
  const json a = context_job(data);
  json b = a;
  b["cutoff"] = 0.9;  // the anchors' bases: only this stage's key differs
  check_stage(a, b, kSkeletalAnchorsStage.name, kSkeletalAnchorsStage.revision);
}

TEST_CASE("planar-coordinates: an entry of another key or a stale revision is recomputed, every method") {
  for (const char* method : {"cauchy-green", "p2p", "conformal", "harmonic", "riemann"}) {
    DYNAMIC_SECTION(method) {
      const json a = planar_job(method);
      json b = a;
      // Another key of the same method; for the chapter-4 methods a finer refinement.
      if (a.contains("refine")) b["refine"]["pieces"] = 30;
      else b["density"] = 7.0;
      check_stage(a, b, kPlanarCoordinatesStage.name, kPlanarCoordinatesStage.revision);
    }
  }
}

// Issue 19: every new field that changes the map enters the riemann unit's key share (and the
// conformal unit's antiderivative), so a job with it never reads the entry of one without it.
TEST_CASE("planar-coordinates: issue 19's Riemann and antiderivative variants have their own keys") {
  const json a = planar_job("riemann");
  SECTION("riemann_formula") {
    json b = a;
    b["riemann_formula"] = "direct-eq4.9";
    check_stage(a, b, kPlanarCoordinatesStage.name, kPlanarCoordinatesStage.revision);
  }
  SECTION("normalise") {
    json b = a;
    b["normalise"] = {{"boundary_point", {10, 50}}};
    check_stage(a, b, kPlanarCoordinatesStage.name, kPlanarCoordinatesStage.revision);
  }
  SECTION("target_shape") {
    json b = a;
    b["target_shape"] = {{"points", {{0, 0}, {60, 0}, {60, 60}, {0, 60}}}, {"centre", {30, 30}}};
    check_stage(a, b, kPlanarCoordinatesStage.name, kPlanarCoordinatesStage.revision);
  }
  SECTION("antiderivative") {
    const json c = planar_job("conformal");
    json b = c;
    b["antiderivative"] = "eq4.7";
    check_stage(c, b, kPlanarCoordinatesStage.name, kPlanarCoordinatesStage.revision);
  }
}

// Issue 17: the anchors key left out the pin mode, the root bone and the skeleton's joints, although
// the vertex fit runs through the Poisson rig they define (and the example rotations through the
// joints): a cache filled by one job served the other, with other frames than its cold run.
TEST_CASE("context jobs that differ only in pin, root or a joint, sharing a cache, give their own cold frames") {
  const fs::path data = deform_test::test_tmp_dir("entry-keys-context");
  fs::create_directories(data);
  json a = context_job(data);
  json b = a;
  SECTION("pin") { b["pin"] = "root-handle"; }
  SECTION("pin all-handles") { b["pin"] = "all-handles"; }
  SECTION("root bone") { b["root"] = 0; }
  SECTION("a joint's position") {
    // The skeleton with its first joint (the pivot of bone 0) moved, bone 0 the root: the fields and
    // the factor do not read joints, the root transform that places the stitched example does.
    a["root"] = b["root"] = 0;
    std::string tgf = read_file_bytes(kCyl + "/skeleton.tgf");
    REQUIRE(tgf.rfind("1 ", 0) == 0);
    tgf.replace(0, tgf.find('\n'), "1 0.02 -0.01 0.03");
    const std::string path = (data / "skeleton-moved.tgf").string();
    write_text_atomic(path, tgf);
    b["skeleton"] = path;
  }
  auto cold = [](const std::string& name, const json& j) {
    const fs::path dir = fresh_dir("entry-keys-cold-" + name);
    REQUIRE(run_job(write_and_load(dir, j), {}).exit_code() == kExitOk);
    return frames(dir);
  };
  const auto cold_a = cold("a", a), cold_b = cold("b", b);
  REQUIRE(cold_a != cold_b);  // the difference shows in the frames
  // One cache folder for both, A first.
  const fs::path shared = fresh_dir("entry-keys-shared");
  json ja = a, jb = b;
  ja["cache"] = jb["cache"] = (shared / "cache").string();
  fs::create_directories(shared / "a");
  fs::create_directories(shared / "b");
  REQUIRE(run_job(write_and_load(shared / "a", ja), {}).exit_code() == kExitOk);
  const RunSummary s = run_job(write_and_load(shared / "b", jb), {});
  REQUIRE(s.exit_code() == kExitOk);
  CHECK(frames(shared / "a") == cold_a);
  CHECK(frames(shared / "b") == cold_b);
}
