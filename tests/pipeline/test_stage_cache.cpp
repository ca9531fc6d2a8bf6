#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.hpp"
#include "pipeline/stage_cache.hpp"

using namespace deform;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(DEFORM_BINARY_DIR) / "test-tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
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

TEST_CASE("the stage cache computes on a miss, reuses on a hit, and keys on content") {
  const fs::path dir = fresh_dir("cache-hit");
  StageCache cache(dir.string());
  int computed = 0;
  ContentHash key;
  key.add(std::string_view("mesh bytes"));
  auto compute = [&] {
    ++computed;
    return make_blob(1.5);
  };
  const Blob a = cache.get_or_compute("stage", key, compute);
  CHECK(computed == 1);
  CHECK(cache.stats().misses == 1);
  // A second process (a new StageCache on the same folder) finds the file.
  StageCache other(dir.string());
  const Blob b = other.get_or_compute("stage", key, compute);
  CHECK(computed == 1);
  CHECK(other.stats().hits == 1);
  CHECK(b.get_d("W") == a.get_d("W"));
  // Another input content is another key.
  ContentHash key2;
  key2.add(std::string_view("mesh bytez"));
  other.get_or_compute("stage", key2, compute);
  CHECK(computed == 2);
  CHECK(cache.file_for("stage", key) != cache.file_for("stage", key2));
}

TEST_CASE("a corrupt or truncated cache file is detected and recomputed, never trusted") {
  const fs::path dir = fresh_dir("cache-corrupt");
  StageCache cache(dir.string());
  ContentHash key;
  key.add(int64_t{42});
  int computed = 0;
  auto compute = [&] {
    ++computed;
    return make_blob(2.5);
  };
  cache.get_or_compute("stage", key, compute);
  const std::string file = cache.file_for("stage", key);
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
  const Blob b = again.get_or_compute("stage", key, compute);
  CHECK(computed == 2);
  CHECK(again.stats().corrupt == 1);
  CHECK(b.get_d("W")(0, 0) == 2.5);
  // ... and the recomputed file is intact again.
  Blob check;
  CHECK(check.deserialize(read_file_bytes(file)));
}

TEST_CASE("atomic writes leave no temporary behind, and a failed write leaves no file") {
  const fs::path dir = fresh_dir("atomic");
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
