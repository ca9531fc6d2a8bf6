#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "stage_cache/stage_cache.hpp"
#include "support/scratch.hpp"

using namespace deform;
using deform_test::ScratchDir;
namespace fs = std::filesystem;

namespace {
constexpr StageId kStage{"stage", 1};
Blob make_blob(double v) {
  Blob b;
  b.put("W", Eigen::MatrixXd(Eigen::MatrixXd::Constant(3, 2, v)));
  b.put("F", Eigen::MatrixXi(Eigen::MatrixXi::Constant(2, 3, 7)));
  b.put("note", std::string("fields"));
  return b;
}
}  // namespace

TEST_CASE("a blob round-trips every entry type exactly") {
  Blob b = make_blob(0.1);
  b.put("c", Eigen::MatrixXcd(Eigen::MatrixXcd::Constant(2, 2, {1.0 / 3, -2.0})));
  b.put("f", Eigen::MatrixXf(Eigen::MatrixXf::Constant(1, 4, 0.25f)));
  Blob r;
  REQUIRE(r.deserialize(b.serialize()));
  CHECK(r.get_d("W") == b.get_d("W"));
  CHECK(r.get_i("F") == b.get_i("F"));
  CHECK(r.get_cd("c") == b.get_cd("c"));
  CHECK(r.get_f("f") == b.get_f("f"));
  CHECK(r.get_text("note") == "fields");
  CHECK_THROWS(r.get_i("W"));  // wrong type
}

TEST_CASE("a blob takes a moved matrix over without copying it, and streams the file serialize() describes") {
  Eigen::MatrixXcd K = Eigen::MatrixXcd::Constant(5, 3, {0.5, -1.0 / 7});
  K(4, 2) = {2.0, 3.0};
  const std::complex<double>* storage = K.data();
  Blob b = make_blob(0.3);
  b.put("K", std::move(K));
  b.put("odd", Eigen::MatrixXf(Eigen::MatrixXf::Constant(1, 3, 0.5f)));  // 12 bytes: padding follows
  b.put("empty", Eigen::MatrixXd(0, 4));
  CHECK(b.view<Eigen::MatrixXcd>("K").data() == storage);  // the moved buffer is the entry
  CHECK(b.view<Eigen::MatrixXcd>("K")(4, 2) == std::complex<double>(2.0, 3.0));

  const ScratchDir dir("blob-stream");
  const std::string file = (dir / "entry.bin").string();
  b.write_file(file);
  CHECK(read_file_bytes(file) == b.serialize());  // byte for byte, checksum included
  Blob r;
  REQUIRE(r.load_file(file) == BlobLoad::kOk);
  CHECK(r.get_cd("K") == b.get_cd("K"));
  CHECK(r.get_d("empty").cols() == 4);

  // A folder in the way: the error names the file and says why.
  try {
    b.write_file(dir.string());
    FAIL("writing onto a folder succeeded");
  } catch (const RuntimeFailure& e) {
    CHECK(std::string(e.what()).find(dir.string()) != std::string::npos);
    CHECK(std::string(e.what()).find("Is a directory") != std::string::npos);
  }
}

TEST_CASE("the stage cache computes on a miss, reuses on a hit, and keys on content") {
  const ScratchDir dir("cache-hit");
  StageCache cache(dir.string());
  int computed = 0;
  ContentHash key;
  key.add(std::string_view("mesh bytes"));
  auto compute = [&] {
    ++computed;
    return make_blob(1.5);
  };
  const Blob a = cache.get_or_compute(kStage, key, "test inputs", compute);
  CHECK(computed == 1);
  CHECK(cache.stats().misses == 1);
  // A second process (a new StageCache on the same folder) finds the file.
  StageCache other(dir.string());
  const Blob b = other.get_or_compute(kStage, key, "test inputs", compute);
  CHECK(computed == 1);
  CHECK(other.stats().hits == 1);
  CHECK(b.get_d("W") == a.get_d("W"));
  // Another input content is another key.
  ContentHash key2;
  key2.add(std::string_view("mesh bytez"));
  other.get_or_compute(kStage, key2, "test inputs", compute);
  CHECK(computed == 2);
  CHECK(cache.file_for(kStage, key) != cache.file_for(kStage, key2));
}

TEST_CASE("a corrupt or truncated cache file is detected and recomputed, never trusted") {
  const ScratchDir dir("cache-corrupt");
  StageCache cache(dir.string());
  ContentHash key;
  key.add(int64_t{42});
  int computed = 0;
  auto compute = [&] {
    ++computed;
    return make_blob(2.5);
  };
  cache.get_or_compute(kStage, key, "test inputs", compute);
  const std::string file = cache.file_for(kStage, key);
  std::string bytes = read_file_bytes(file);
  SECTION("one flipped byte") {
    bytes[bytes.size() / 2] ^= 0x01;
  }
  SECTION("truncated") {
    bytes.resize(bytes.size() - 9);
  }
  SECTION("empty") {
    bytes.clear();
  }
  write_text_atomic(file, bytes);
  StageCache again(dir.string());
  const Blob b = again.get_or_compute(kStage, key, "test inputs", compute);
  CHECK(computed == 2);
  CHECK(again.stats().corrupt == 1);
  CHECK(b.get_d("W")(0, 0) == 2.5);
  // ... and the recomputed file is intact again.
  Blob check;
  CHECK(check.deserialize(read_file_bytes(file)));
}

TEST_CASE("a blob read from a file maps it: views see the stored values, aligned, and outlive the loader") {
  const ScratchDir dir("blob-map");
  Blob b = make_blob(0.75);
  Eigen::MatrixXcd c(5, 3);
  for (Eigen::Index i = 0; i < c.size(); ++i) c(i) = {0.5 * static_cast<double>(i), -1.0 / (1.0 + static_cast<double>(i))};
  b.put("c", c);
  b.put("z", Eigen::MatrixXcf(c.cast<std::complex<float>>()));
  const std::string file = (dir / "b.deformcache").string();
  write_text_atomic(file, b.serialize());
  Eigen::Map<const Eigen::MatrixXcd> view(nullptr, 0, 0);
  {
    Blob loaded;
    REQUIRE(loaded.load_file(file) == BlobLoad::kOk);
    Blob copy = loaded;  // copies share the mapping
    new (&view) Eigen::Map<const Eigen::MatrixXcd>(copy.view<Eigen::MatrixXcd>("c"));
    CHECK(reinterpret_cast<uintptr_t>(view.data()) % 64 == 0);
    CHECK(copy.get_cf("z") == b.get_cf("z"));
    CHECK(copy.get_text("note") == "fields");
    loaded = Blob();
    CHECK(Eigen::MatrixXcd(view) == c);  // the copy keeps the mapping alive
  }
  Blob missing;
  CHECK(missing.load_file((dir / "none").string()) == BlobLoad::kMissing);
  CHECK(missing.load_file(dir.string()) == BlobLoad::kUnreadable);  // a directory
}

TEST_CASE("blob entries are checked for type, shape and finiteness") {
  Blob b = make_blob(1.0);
  CHECK(b.mismatch<Eigen::MatrixXd>("W", 3, 2).empty());
  CHECK(b.mismatch<Eigen::MatrixXd>("W", -1, 2).empty());
  CHECK(b.mismatch<Eigen::MatrixXd>("W", 4, 2) == "entry 'W' is 3 x 2, expected 4 x 2");
  CHECK(b.mismatch<Eigen::MatrixXf>("W", 3, 2) == "entry 'W' holds double values, expected float");
  CHECK(b.mismatch<Eigen::MatrixXd>("V", 3, 2) == "entry 'V' is missing");
  Eigen::MatrixXd W = b.get_d("W");
  W(2, 1) = std::numeric_limits<double>::quiet_NaN();
  b.put("W", W);
  CHECK(b.mismatch<Eigen::MatrixXd>("W", 3, 2) == "entry 'W' holds a non-finite value");
  CHECK(b.rows("F") == 2);
  CHECK(b.rows("none") == -1);
}

TEST_CASE("a cache entry that fails the caller's check is recomputed and replaced") {
  const ScratchDir dir("cache-check");
  ContentHash key;
  key.add(int64_t{7});
  int computed = 0;
  auto compute = [&] {
    ++computed;
    return make_blob(2.0);
  };
  auto positive = [](const Blob& b) { return b.get_d("W")(0, 0) > 0 ? std::string() : std::string("W is not positive"); };
  StageCache cache(dir.string());
  Blob refused = make_blob(-3.0);  // intact and of this key, but refused by the check
  refused.set_key(StageCache::key_record(kStage, key, "test inputs"));
  write_text_atomic(cache.file_for(kStage, key), refused.serialize());
  const Blob c = cache.get_or_compute(kStage, key, "test inputs", compute, positive);
  CHECK(computed == 1);
  CHECK(cache.stats().mismatched == 1);
  CHECK(cache.stats().hits == 0);
  CHECK(c.get_d("W")(0, 0) == 2.0);
  StageCache again(dir.string());
  CHECK(again.get_or_compute(kStage, key, "test inputs", compute, positive).get_d("W")(0, 0) == 2.0);
  CHECK(again.stats().hits == 1);
  CHECK(computed == 1);
}

TEST_CASE("an unreadable cache file is reported as unreadable, not corrupt, and recomputed") {
  ContentHash key;
  key.add(int64_t{8});
  int computed = 0;
  auto compute = [&] {
    ++computed;
    return make_blob(1.0);
  };
  SECTION("a directory at the entry's path (it cannot be replaced either: the run goes on uncached)") {
    const ScratchDir dir("cache-unreadable-dir");
    StageCache cache(dir.string());
    fs::create_directories(fs::path(cache.file_for(kStage, key)) / "x");
    const Blob b = cache.get_or_compute(kStage, key, "test inputs", compute);
    CHECK(cache.stats().unreadable == 1);
    CHECK(cache.stats().corrupt == 0);
    CHECK(b.get_d("W")(0, 0) == 1.0);
  }
  SECTION("a file without read permission") {
    const ScratchDir dir("cache-unreadable-mode");
    StageCache cache(dir.string());
    write_text_atomic(cache.file_for(kStage, key), make_blob(1.0).serialize());
    fs::permissions(cache.file_for(kStage, key), fs::perms::none);
    if (::geteuid() == 0) {
      WARN("running as root: a mode-000 file stays readable; only the directory case applies");
      return;
    }
    const Blob b = cache.get_or_compute(kStage, key, "test inputs", compute);
    CHECK(cache.stats().unreadable == 1);
    CHECK(cache.stats().corrupt == 0);
    CHECK(b.get_d("W")(0, 0) == 1.0);
  }
  CHECK(computed == 1);
}

TEST_CASE("a stage's algorithm revision is part of its cache key") {
  StageCache cache("/nonexistent");
  ContentHash key;
  key.add(int64_t{9});
  CHECK(cache.file_for(StageId{"stage", 1}, key) != cache.file_for(StageId{"stage", 2}, key));
  CHECK(cache.file_for(StageId{"stage", 1}, key) == cache.file_for(StageId{"stage", 1}, key));
  CHECK(cache.file_for(StageId{"other", 1}, key) != cache.file_for(StageId{"stage", 1}, key));
}

TEST_CASE("atomic writes leave no temporary behind, and a failed write leaves no file") {
  const ScratchDir dir("atomic");
  const std::string target = (dir / "sub" / "frame.0001.obj").string();
  write_text_atomic(target, "v 0 0 0\n");
  CHECK(read_file_bytes(target) == "v 0 0 0\n");
  CHECK_THROWS(write_file_atomic((dir / "sub" / "frame.0002.obj").string(), [](const std::string& tmp) {
    std::ofstream(tmp) << "half a frame";
    throw std::runtime_error("killed");
  }));
  CHECK_FALSE(fs::exists(dir / "sub" / "frame.0002.obj"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 1);  // only frame.0001.obj: no temporaries
}
