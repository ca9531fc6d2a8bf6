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
#include "pipeline/pipeline_fixtures.hpp"

using namespace deform;
using nlohmann::json;
namespace fs = std::filesystem;
using deform_test::ScratchDir;
using deform_test::kCyl;
using deform_test::write_and_load;

namespace {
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

// Rewrites the job's cache file of one stage (named by its prefix, e.g. "skeletal-fields") through
// `edit`, keeping the checksum valid.
void tamper(const fs::path& cache_dir, const std::string& stage, const std::function<void(Blob&)>& edit) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(cache_dir))
    if (e.path().extension() == ".deformcache" && e.path().filename().string().rfind(stage + "-", 0) == 0)
      files.push_back(e.path());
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

// Runs the job once (cold), tampers with one stage's entry, reruns: the rerun must notice and
// recompute that stage (the other stages' entries stay hits).
void check_recomputed(const json& j, const std::string& stem, const std::string& stage,
                      const std::function<void(Blob&)>& edit) {
  const ScratchDir dir("cache-entry-checks");
  const Job job = write_and_load(dir, j);
  const RunSummary cold = run_job(job, {});
  REQUIRE(cold.frames_written == 2);
  const int stages = cold.cache.misses;
  const auto clean = frames(dir, stem);
  tamper(dir / "cache", stage, edit);
  fs::remove_all(dir / "out");
  const RunSummary s = run_job(job, {});
  CHECK(s.frames_written == 2);
  CHECK(s.cache.hits == stages - 1);
  CHECK(s.cache.mismatched == 1);
  CHECK(s.exit_code() == kExitOk);
  CHECK(frames(dir, stem) == clean);
  // The recomputed entry was stored again and is now a plain hit.
  const RunSummary again = run_job(job, {});
  CHECK(again.cache.hits == stages);
  CHECK(again.cache.mismatched == 0);
  CHECK(frames(dir, stem) == clean);
}
}  // namespace

TEST_CASE("planar cache entries that do not fit the job are recomputed, not used") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SECTION("face indices beyond the points (crashed with SIGSEGV)") {
    check_recomputed(planar_job(), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXi F = b.get_i("F");
      F(0, 0) = 1 << 28;
      b.put("F", F);
    });
  }
  SECTION("coordinates with one column too few (gave wrong frames, exit 0)") {
    check_recomputed(planar_job(), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXcd K = b.get_cd("K");
      b.put("K", Eigen::MatrixXcd(K.leftCols(K.cols() - 1)));
    });
  }
  SECTION("coordinates for fewer points than the entry lists") {
    check_recomputed(planar_job(), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXcd K = b.get_cd("K");
      b.put("K", Eigen::MatrixXcd(K.topRows(K.rows() / 2)));
    });
  }
  SECTION("a NaN coordinate") {
    check_recomputed(planar_job(), "p", "planar-coordinates", [&](Blob& b) {
      Eigen::MatrixXcd K = b.get_cd("K");
      K(0, 0) = {nan, 0};
      b.put("K", K);
    });
  }
  SECTION("the coordinates stored in single precision for a double job") {
    check_recomputed(planar_job(), "p", "planar-coordinates", [](Blob& b) { b.put("K", Eigen::MatrixXcf(b.get_cd("K").cast<std::complex<float>>())); });
  }
  SECTION("a missing entry") {
    check_recomputed(planar_job(), "p", "planar-coordinates", [](Blob& b) {
      Blob c;
      c.set_key(b.key());  // the entry stays this job's: only its contents are edited
      c.put("points", b.get_cd("points"));
      c.put("F", b.get_i("F"));
      b = c;
    });
  }
}

TEST_CASE("skeletal cache entries that do not fit the job are recomputed, not used") {
  SECTION("fields for fewer vertices") {
    check_recomputed(skeletal_job(), "c", "skeletal-fields", [](Blob& b) {
      Eigen::MatrixXd W = b.get_d("W");
      b.put("W", Eigen::MatrixXd(W.topRows(W.rows() - 3)));
    });
  }
  SECTION("an infinite weight") {
    check_recomputed(skeletal_job(), "c", "skeletal-fields", [](Blob& b) {
      Eigen::MatrixXd W = b.get_d("W");
      W(5, 0) = std::numeric_limits<double>::infinity();
      b.put("W", W);
    });
  }
  SECTION("the fields as integers") {
    check_recomputed(skeletal_job(), "c", "skeletal-fields", [](Blob& b) { b.put("W", Eigen::MatrixXi(b.get_d("W").cast<int>())); });
  }
}

// The Poisson factor entry (kSkeletalPoissonStage): indices out of range would write outside the
// solve's arrays, a NaN would give NaN frames; each must be caught by the stitcher's checks.
TEST_CASE("a skeletal Poisson factor entry that does not fit is recomputed, not used") {
  const std::string stage = "skeletal-poisson";
  const auto edit_int = [](const std::string& name, const std::function<void(Eigen::MatrixXi&)>& f) {
    return [=](Blob& b) {
      Eigen::MatrixXi m = b.get_i(name);
      f(m);
      b.put(name, m);
    };
  };
  SECTION("a factor row index beyond the free vertices") {
    check_recomputed(skeletal_job(), "c", stage, edit_int("lrow", [](Eigen::MatrixXi& m) { m(0, 0) = 1 << 28; }));
  }
  SECTION("a factor row index above the diagonal") {
    check_recomputed(skeletal_job(), "c", stage, edit_int("lrow", [](Eigen::MatrixXi& m) { m(0, 0) = 0; }));
  }
  SECTION("a permutation that repeats an index") {
    check_recomputed(skeletal_job(), "c", stage, edit_int("perm", [](Eigen::MatrixXi& m) { m(1, 0) = m(0, 0); }));
  }
  SECTION("a Laplacian column index beyond its block") {
    check_recomputed(skeletal_job(), "c", stage, edit_int("Lfp_inner", [](Eigen::MatrixXi& m) { m(0, 0) = -1; }));
  }
  SECTION("row starts of the wrong length") {
    check_recomputed(skeletal_job(), "c", stage, [](Blob& b) {
      const Eigen::MatrixXi m = b.get_i("Lff_outer");
      b.put("Lff_outer", Eigen::MatrixXi(m.topRows(m.rows() - 1)));
    });
  }
  SECTION("a negative block shape") {
    check_recomputed(skeletal_job(), "c", stage, edit_int("Lff_shape", [](Eigen::MatrixXi& m) { m(0, 0) = -5; }));
  }
  SECTION("a NaN in the factor") {
    check_recomputed(skeletal_job(), "c", stage, [](Blob& b) {
      Eigen::MatrixXd m = b.get_d("lval");
      m(3, 0) = std::numeric_limits<double>::quiet_NaN();
      b.put("lval", m);
    });
  }
  SECTION("1/D for one vertex too few") {
    check_recomputed(skeletal_job(), "c", stage, [](Blob& b) {
      const Eigen::MatrixXd m = b.get_d("dinv");
      b.put("dinv", Eigen::MatrixXd(m.topRows(m.rows() - 1)));
    });
  }
  SECTION("the factor stored as floats") {
    check_recomputed(skeletal_job(), "c", stage,
                     [](Blob& b) { b.put("lval", Eigen::MatrixXf(b.get_d("lval").cast<float>())); });
  }
  SECTION("a missing entry (1/D)") {
    check_recomputed(skeletal_job(), "c", stage, [](Blob& b) {
      Blob c;
      c.set_key(b.key());  // the entry stays this job's: only its contents are edited
      for (const char* name : {"Lff_shape", "Lff_outer", "Lff_inner", "Lfp_shape", "Lfp_outer", "Lfp_inner", "perm", "lcol", "lrow"})
        c.put(name, b.get_i(name));
      for (const char* name : {"Lff_value", "Lfp_value", "lval"}) c.put(name, b.get_d(name));
      b = c;
    });
  }
}

TEST_CASE("chapter-4 cache entries that do not fit the job are recomputed, not used") {
  // the L-shaped cage of planar_job() with a coarse uniform refinement (a fast precompute)
  const auto with = [](const std::string& method) {
    json j = planar_job();
    j["method"] = method;
    j["refine"] = {{"mode", "uniform"}, {"pieces", 24}};
    if (method == "riemann") {
      j["centre"] = {25, 25};
      j["keys"] = {{{"frame", 1}}, {{"frame", 2}}};
    }
    return j;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SECTION("conformal: a refined-cage basis index past the functions (would be read out of bounds)") {
    check_recomputed(with("conformal"), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXi layout = b.get_i("conformal.refined.layout");
      layout(0, 4) = 1 << 20;
      b.put("conformal.refined.layout", layout);
    });
  }
  SECTION("conformal: a boundary sample on a piece the cage does not have") {
    check_recomputed(with("conformal"), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXi piece = b.get_i("conformal.samples.piece");
      piece(0, 0) = -3;
      b.put("conformal.samples.piece", piece);
    });
  }
  SECTION("conformal: Hilbert coordinates one column short") {
    check_recomputed(with("conformal"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXcd H = b.get_cd("conformal.hilbert_at_samples");
      b.put("conformal.hilbert_at_samples", Eigen::MatrixXcd(H.leftCols(H.cols() - 1)));
    });
  }
  SECTION("conformal: a refinement report that is no JSON") {
    check_recomputed(with("conformal"), "p", "planar-coordinates", [](Blob& b) { b.put("conformal.report", std::string("{\"mode\": ")); });
  }
  // Issue 17: Hb and edge.S were used with no check of their shapes; with sizes edited down the
  // per-frame products read past the matrices (fit_max 4e260, edge errors of 179 degrees, exit 0).
  SECTION("harmonic: the boundary-fit matrix Hb with rows cut off") {
    check_recomputed(with("harmonic"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXd H = b.get_d("Hb");
      b.put("Hb", Eigen::MatrixXd(H.topRows(H.rows() / 2)));
    });
  }
  SECTION("conformal: the theta sampling edge.S with rows cut off") {
    check_recomputed(with("conformal"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXd S = b.get_d("edge.S");
      b.put("edge.S", Eigen::MatrixXd(S.topRows(S.rows() / 2)));
    });
  }
  SECTION("conformal: the theta sampling edge.S with columns cut off") {
    check_recomputed(with("conformal"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXd S = b.get_d("edge.S");
      b.put("edge.S", Eigen::MatrixXd(S.leftCols(S.cols() - 2)));
    });
  }
  SECTION("harmonic: Hilbert coefficients for another refinement") {
    check_recomputed(with("harmonic"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXcd H = b.get_cd("harmonic.hilbert");
      b.put("harmonic.hilbert", Eigen::MatrixXcd(H.topRows(H.rows() - 2)));
    });
  }
  SECTION("riemann: a NaN coefficient") {
    check_recomputed(with("riemann"), "p", "planar-coordinates", [&](Blob& b) {
      Eigen::MatrixXcd c = b.get_cd("riemann.coefficients");
      c(0, 0) = {nan, 0};
      b.put("riemann.coefficients", c);
    });
  }
  SECTION("riemann: anchors that are not r (samples + 1) rows") {
    check_recomputed(with("riemann"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXcd a = b.get_cd("riemann.anchors");
      b.put("riemann.anchors", Eigen::MatrixXcd(a.topRows(a.rows() - 1)));
    });
  }
  SECTION("riemann: anchor angles of another count than the anchors, a NaN automorphism") {
    check_recomputed(with("riemann"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXd t = b.get_d("riemann.anchor_angles");
      b.put("riemann.anchor_angles", Eigen::MatrixXd(t.topRows(t.rows() - 1)));
    });
    check_recomputed(with("riemann"), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXcd m = b.get_cd("riemann.mobius");
      m(0, 0) = {std::numeric_limits<double>::quiet_NaN(), 0};
      b.put("riemann.mobius", m);
    });
  }
  SECTION("riemann: eq. 4.9's coefficients of another count than its refinement's, a NaN error bound") {
    check_recomputed(with("riemann"), "p", "planar-coordinates", [](Blob& b) {
      const Eigen::MatrixXcd c = b.get_cd("riemann.direct.coefficients");
      b.put("riemann.direct.coefficients", Eigen::MatrixXcd(c.topRows(c.rows() - 1)));
    });
    check_recomputed(with("riemann"), "p", "planar-coordinates", [](Blob& b) {
      Eigen::MatrixXd e(1, 1);
      e(0, 0) = std::numeric_limits<double>::quiet_NaN();
      b.put("riemann.direct.error", e);
    });
  }
  SECTION("riemann: the refined cage missing") {
    check_recomputed(with("riemann"), "p", "planar-coordinates", [](Blob& b) {
      Blob c;
      c.set_key(b.key());  // the entry stays this job's: only its contents are edited
      for (const char* e : {"points", "F", "K", "boundary_modulus_error", "refinement", "riemann.coefficients"}) {
        if (std::string(e) == "refinement") c.put(e, b.get_text(e));
        else if (std::string(e) == "F") c.put(e, b.get_i(e));
        else if (std::string(e) == "boundary_modulus_error") c.put(e, b.get_d(e));
        else c.put(e, b.get_cd(e));
      }
      b = c;
    });
  }
}
