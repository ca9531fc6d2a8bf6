// Cache entries with a valid checksum whose contents do not fit the job (issue 10): wrong sizes,
// non-finite values, a wrong scalar type, a missing entry. Each must be detected on load and the
// stage recomputed, giving the same frames as a run without the cache.
#include <catch2/catch.hpp>

#include <complex>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/blob.hpp"
#include "pipeline/run_job.hpp"

using namespace deform;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {
const std::string kCyl = DEFORM_DATA "/skinning/cylinder";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

Job write_and_load(const fs::path& dir, const json& j) {
  const std::string path = (dir / "job.json").string();
  write_text_atomic(path, j.dump(2));
  return load_job(path);
}

json planar_job() {
  json cage = json::array(), target = json::array();
  const std::complex<double> a(0.8, 0.35), b(12.5, -4.0);
  for (std::complex<double> z : {std::complex<double>(10, 10), {10, 90}, {40, 90}, {40, 40}, {90, 40}, {90, 10}}) {
    cage.push_back({z.real(), z.imag()});
    const auto w = a * z + b;
    target.push_back({w.real(), w.imag()});
  }
  return {{"kind", "planar"}, {"method", "cauchy-green"}, {"cage", {{"points", cage}}}, {"density", 6.0},
          {"keys", {{{"frame", 1}, {"cage", cage}}, {{"frame", 2}, {"cage", target}}}},
          {"cache", "cache"}, {"output", {{"mesh", "out/p.####.obj"}}}};
}

json skeletal_job() {
  return {{"kind", "skeletal"}, {"rest", kCyl + "/rest.obj"}, {"skeleton", kCyl + "/skeleton.tgf"},
          {"handles", kCyl + "/handles.dmat"},
          {"poses", {{"keys", {{{"frame", 1}, {"bones", {{"0", {0, 0, 0}}}}}, {{"frame", 2}, {"bones", {{"0", {0, 0, 90}}}}}}}}},
          {"method", "poisson"}, {"root", 1}, {"cache", "cache"}, {"output", {{"mesh", "out/c.####.obj"}}}};
}

// Rewrites the job's only cache file through `edit`, keeping the checksum valid.
void tamper(const fs::path& cache_dir, const std::function<void(Blob&)>& edit) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache_dir))
    if (e.path().extension() == ".deformcache") files.push_back(e.path());
  REQUIRE(files.size() == 1);
  Blob b;
  REQUIRE(b.deserialize(read_file_bytes(files[0].string())));
  edit(b);
  write_text_atomic(files[0].string(), b.serialize());
}

std::vector<std::string> frames(const fs::path& dir, const std::string& stem) {
  return {read_file_bytes((dir / ("out/" + stem + ".0001.obj")).string()),
          read_file_bytes((dir / ("out/" + stem + ".0002.obj")).string())};
}

// Runs the job once (cold), tampers with the entry, reruns: the rerun must notice and recompute.
void check_recomputed(const json& j, const std::string& stem, const std::function<void(Blob&)>& edit) {
  const fs::path dir = fresh_dir("cache-entry-checks");
  const Job job = write_and_load(dir, j);
  REQUIRE(run_job(job, {}).frames_written == 2);
  const auto clean = frames(dir, stem);
  tamper(dir / "cache", edit);
  fs::remove_all(dir / "out");
  const RunSummary s = run_job(job, {});
  CHECK(s.frames_written == 2);
  CHECK(s.cache.hits == 0);
  CHECK(s.cache.mismatched == 1);
  CHECK(s.exit_code() == kExitOk);
  CHECK(frames(dir, stem) == clean);
  // The recomputed entry was stored again and is now a plain hit.
  const RunSummary again = run_job(job, {});
  CHECK(again.cache.hits == 1);
  CHECK(frames(dir, stem) == clean);
}
}  // namespace

TEST_CASE("planar cache entries that do not fit the job are recomputed, not used") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SECTION("face indices beyond the points (crashed with SIGSEGV)") {
    check_recomputed(planar_job(), "p", [](Blob& b) {
      Eigen::MatrixXi F = b.get_i("F");
      F(0, 0) = 1 << 28;
      b.put("F", F);
    });
  }
  SECTION("coordinates with one column too few (gave wrong frames, exit 0)") {
    check_recomputed(planar_job(), "p", [](Blob& b) {
      Eigen::MatrixXcd K = b.get_cd("K");
      b.put("K", Eigen::MatrixXcd(K.leftCols(K.cols() - 1)));
    });
  }
  SECTION("coordinates for fewer points than the entry lists") {
    check_recomputed(planar_job(), "p", [](Blob& b) {
      Eigen::MatrixXcd K = b.get_cd("K");
      b.put("K", Eigen::MatrixXcd(K.topRows(K.rows() / 2)));
    });
  }
  SECTION("a NaN coordinate") {
    check_recomputed(planar_job(), "p", [&](Blob& b) {
      Eigen::MatrixXcd K = b.get_cd("K");
      K(0, 0) = {nan, 0};
      b.put("K", K);
    });
  }
  SECTION("the coordinates stored in single precision for a double job") {
    check_recomputed(planar_job(), "p", [](Blob& b) { b.put("K", Eigen::MatrixXcf(b.get_cd("K").cast<std::complex<float>>())); });
  }
  SECTION("a missing entry") {
    check_recomputed(planar_job(), "p", [](Blob& b) {
      Blob c;
      c.put("points", b.get_cd("points"));
      c.put("F", b.get_i("F"));
      b = c;
    });
  }
}

TEST_CASE("skeletal cache entries that do not fit the job are recomputed, not used") {
  SECTION("fields for fewer vertices") {
    check_recomputed(skeletal_job(), "c", [](Blob& b) {
      Eigen::MatrixXd W = b.get_d("W");
      b.put("W", Eigen::MatrixXd(W.topRows(W.rows() - 3)));
    });
  }
  SECTION("an infinite weight") {
    check_recomputed(skeletal_job(), "c", [](Blob& b) {
      Eigen::MatrixXd W = b.get_d("W");
      W(5, 0) = std::numeric_limits<double>::infinity();
      b.put("W", W);
    });
  }
  SECTION("the fields as integers") {
    check_recomputed(skeletal_job(), "c", [](Blob& b) { b.put("W", Eigen::MatrixXi(b.get_d("W").cast<int>())); });
  }
}
