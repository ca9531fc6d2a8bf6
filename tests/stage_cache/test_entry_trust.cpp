// Issue 17: a cache entry is bound to its key (the key record in its header), and a loaded entry
// cannot be hurt by what happens to its file afterwards (a mapped file truncated in place raised
// SIGBUS at the next read of its views).
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/guarded_mapping.hpp"
#include "stage_cache/stage_cache.hpp"

using namespace deform;
namespace fs = std::filesystem;
using deform_test::fresh_dir;

namespace {
constexpr StageId kStage{"stage", 3};


Blob blob_of(double v) {
  Blob b;
  b.put("W", Eigen::MatrixXd(Eigen::MatrixXd::Constant(4, 3, v)));
  return b;
}

ContentHash key_of(int64_t v) {
  ContentHash k;
  k.add(v);
  return k;
}
}  // namespace

// The loss of a guarded mapping is sticky for the process (nothing computed since may be written),
// so each case runs in a child process: its exit code says what it saw, a signal that it crashed.
int in_child(const std::function<int()>& body) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 99;
    try {
      code = body();
    } catch (...) {
      code = 98;
    }
    std::_Exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 1000 + WTERMSIG(status);  // SIGBUS: 1007
  return WEXITSTATUS(status);
}

/// A blob file of several MB (mapped, not read: core/blob.cpp kMapFrom), W's values all nonzero.
Eigen::MatrixXd big_blob_file(const std::string& file) {
  Eigen::MatrixXd W(200000, 3);
  for (Eigen::Index i = 0; i < W.size(); ++i) W.data()[i] = 0.5 * double(i) + 7.25;
  Blob b;
  b.put("W", W);
  b.write_file(file);
  return W;
}

TEST_CASE("a mapped entry whose file is truncated in place does not crash the task (was SIGBUS)") {
  const fs::path dir = fresh_dir("entry-truncated");
  const std::string file = (dir / "big.deformcache").string();
  const Eigen::MatrixXd W = big_blob_file(file);
  const int code = in_child([&] {
    Blob loaded;
    if (loaded.load_file(file) != BlobLoad::kOk) return 2;
    const auto view = loaded.view<Eigen::MatrixXd>("W");
    if ((view.array() == W.array()).count() != W.size()) return 3;
    check_guarded_mappings();  // intact so far: no throw
    // Truncated under the running task: a user's `truncate`, a full disk on a network share.
    fs::resize_file(file, 100);
    // Every value read (no early exit: the pages past the truncation must be touched).
    const Eigen::Index same = (view.array() == W.array()).count();
    if (same == W.size()) return 4;  // the pages past the new end cannot still hold the values
    // Nothing computed since is placed, and the error names the file.
    try {
      write_text_atomic((dir / "frame.obj").string(), "v 0 0 0\n");
      return 5;
    } catch (const RuntimeFailure& e) {
      if (std::string(e.what()).find(file) == std::string::npos) return 6;
    }
    if (fs::exists(dir / "frame.obj")) return 7;
    try {
      check_guarded_mappings();
      return 8;
    } catch (const RuntimeFailure&) {
    }
    return 0;
  });
  CHECK(code == 0);
}

TEST_CASE("a mapped file that shrinks before its load is refused as corrupt, and nothing is poisoned") {
  const fs::path dir = fresh_dir("entry-truncated-before");
  const std::string file = (dir / "big.deformcache").string();
  big_blob_file(file);
  const int code = in_child([&] {
    // Mapped at its full size, then cut: the checksum pass reads past the end (zeros after the
    // fault). The load says corrupt; the loss is dismissed, since nothing used the mapping.
    const size_t size = fs::file_size(file);
    const int fd = ::open(file.c_str(), O_RDONLY);
    int slot = -1;
    auto map = map_guarded(fd, size, file, &slot);
    ::close(fd);
    if (!map) return 2;
    fs::resize_file(file, 4096);
    const char* p = static_cast<const char*>(map.get());
    uint64_t sum = 0;
    for (size_t i = 0; i < size; i += 4096) sum += static_cast<unsigned char>(p[i]);  // faults past 4096
    if (!guarded_mapping_lost(slot)) return 3;
    dismiss_guarded_mapping(slot);
    map.reset();
    check_guarded_mappings();  // dismissed: no throw
    Blob b;
    if (b.load_file(file) != BlobLoad::kCorrupt) return 4;
    write_text_atomic((dir / "frame.obj").string(), "v 0 0 0\n");  // not poisoned
    return sum == 0 ? 5 : 0;
  });
  CHECK(code == 0);
}

TEST_CASE("a blob keeps its key record through a file and a serialization") {
  const fs::path dir = fresh_dir("entry-key-record");
  Blob b = blob_of(1.5);
  b.set_key("stage: x\nkey: 00ff\n");
  const std::string file = (dir / "b.deformcache").string();
  b.write_file(file);
  Blob loaded;
  REQUIRE(loaded.load_file(file) == BlobLoad::kOk);
  CHECK(loaded.key() == "stage: x\nkey: 00ff\n");
  Blob r;
  REQUIRE(r.deserialize(b.serialize()));
  CHECK(r.key() == b.key());
  CHECK(r.serialize() == b.serialize());
}

TEST_CASE("a blob of the previous format (no key record) loads as another format, not misread") {
  const fs::path dir = fresh_dir("entry-old-format");
  // The layout of format 2, checksum valid: magic DFMBLOB2, count, one entry, checksum.
  std::string s = "DFMBLOB2";
  auto put64 = [&s](int64_t v) { s.append(reinterpret_cast<const char*>(&v), 8); };
  put64(1);
  put64(1);
  s += "W";
  s += 'd';
  put64(1);
  put64(1);
  put64(8);
  s.append((64 - s.size() % 64) % 64, '\0');
  const double v = 2.0;
  s.append(reinterpret_cast<const char*>(&v), 8);
  const uint64_t sum = hash_bytes(s.data(), s.size());
  s.append(reinterpret_cast<const char*>(&sum), 8);
  const std::string file = (dir / "old.deformcache").string();
  write_text_atomic(file, s);
  Blob b;
  std::string why;
  CHECK(b.load_file(file, &why) == BlobLoad::kOtherFormat);
  CHECK(why.find("format 2") != std::string::npos);
  CHECK_FALSE(b.has("W"));

  // Through the cache: recomputed with a warning, counted, and replaced by a current entry.
  StageCache cache(dir.string());
  const ContentHash key = key_of(1);
  fs::copy_file(file, cache.file_for(kStage, key));
  int computed = 0;
  const Blob c = cache.get_or_compute(kStage, key, "one", [&] { return ++computed, blob_of(4.0); });
  CHECK(computed == 1);
  CHECK(cache.stats().other_key == 1);
  CHECK(c.get_d("W")(0, 0) == 4.0);
  StageCache again(dir.string());
  again.get_or_compute(kStage, key, "one", [&] { return ++computed, blob_of(4.0); });
  CHECK(again.stats().hits == 1);
  CHECK(computed == 1);
}

TEST_CASE("an entry of another key copied over this key's file is recomputed, not used") {
  const fs::path dir = fresh_dir("entry-other-key");
  StageCache cache(dir.string());
  int computed = 0;
  cache.get_or_compute(kStage, key_of(1), "one", [&] { return ++computed, blob_of(1.0); });
  cache.get_or_compute(kStage, key_of(2), "two", [&] { return ++computed, blob_of(2.0); });
  REQUIRE(computed == 2);
  // Same stage, same shapes: only the key tells them apart.
  fs::copy_file(cache.file_for(kStage, key_of(2)), cache.file_for(kStage, key_of(1)), fs::copy_options::overwrite_existing);
  StageCache again(dir.string());
  const Blob b = again.get_or_compute(kStage, key_of(1), "one", [&] { return ++computed, blob_of(1.0); });
  CHECK(computed == 3);
  CHECK(again.stats().other_key == 1);
  CHECK(again.stats().mismatched == 1);
  CHECK(b.get_d("W")(0, 0) == 1.0);
  // Replaced: a hit now.
  StageCache third(dir.string());
  CHECK(third.get_or_compute(kStage, key_of(1), "one", [&] { return ++computed, blob_of(1.0); }).get_d("W")(0, 0) == 1.0);
  CHECK(third.stats().hits == 1);
  CHECK(computed == 3);
}

TEST_CASE("an entry whose key record names another revision, version or stage is recomputed") {
  const fs::path dir = fresh_dir("entry-stale-revision");
  const ContentHash key = key_of(5);
  const std::string record = StageCache::key_record(kStage, key, "five");
  auto replace_line = [&](const std::string& field, const std::string& value) {
    const size_t at = record.find(field + ": ");
    const size_t end = record.find('\n', at);
    return record.substr(0, at) + field + ": " + value + record.substr(end);
  };
  for (const std::string& stale : {replace_line("revision", "2"), replace_line("version", "0.0.1"),
                                   replace_line("stage", "other"), replace_line("key", std::string(64, '0')),
                                   std::string()}) {
    StageCache cache(dir.string());
    Blob b = blob_of(-1.0);
    b.set_key(stale);
    write_text_atomic(cache.file_for(kStage, key), b.serialize());
    int computed = 0;
    const Blob c = cache.get_or_compute(kStage, key, "five", [&] { return ++computed, blob_of(5.0); });
    INFO(stale);
    CHECK(computed == 1);
    CHECK(cache.stats().other_key == 1);
    CHECK(c.get_d("W")(0, 0) == 5.0);
  }
  // The record itself: every compared field, and the description on one line.
  const std::string r = StageCache::key_record(kStage, key, "two\nlines");
  CHECK(r.find("stage: stage\n") == 0);
  CHECK(r.find("\nrevision: 3\n") != std::string::npos);
  CHECK(r.find("\nkey: " + std::string()) != std::string::npos);
  CHECK(r.find("\ninputs: two lines\n") != std::string::npos);
}

TEST_CASE("the wide hash tells apart keys the file name's hash does not see") {
  // Not a collision search: the 256 bits are a different digest of the same state, and every lane
  // of the state feeds them.
  ContentHash a, b;
  a.add(int64_t{1});
  b.add(int64_t{2});
  CHECK(a.wide_hex().size() == 64);
  CHECK(a.wide_hex() != b.wide_hex());
  CHECK(a.wide_hex().substr(0, 16) != a.hex());
  ContentHash c;
  c.add(int64_t{1});
  CHECK(c.wide_hex() == a.wide_hex());
}
