// The atomic writers refuse to replace what is not a regular file (issue 17): a FIFO or a folder at
// the target stays as it was and the error is exit 2, naming the path. Made in a scratch folder,
// never under /dev.
#include <catch2/catch.hpp>

#include "support/scratch.hpp"

#include <sys/stat.h>

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;
using deform_test::fresh_dir;
using namespace deform;

namespace {
// The exit code and message of what `f` throws; {-1, ""} if it throws nothing.
template <class F>
std::pair<int, std::string> thrown(F f) {
  try {
    f();
  } catch (const Error& e) {
    return {e.exit_code(), e.what()};
  }
  return {-1, ""};
}
}  // namespace

TEST_CASE("write_text_atomic refuses a FIFO or a folder at its path and leaves it") {
  const fs::path dir = fresh_dir("core-target-write");
  const fs::path fifo = dir / "report.json", folder = dir / "frame.obj";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  fs::create_directories(folder);
  for (const fs::path& p : {fifo, folder}) {
    const auto [code, message] = thrown([&] { write_text_atomic(p.string(), "x\n"); });
    INFO(message);
    CHECK(code == kExitBadJob);
    CHECK(message.rfind(p.string() + ": exists and is a ", 0) == 0);
  }
  CHECK(fs::is_fifo(fs::symlink_status(fifo)));
  CHECK(fs::is_directory(folder));
  CHECK(thrown([&] { write_text_atomic_if_absent(fifo.string(), "x\n"); }).first == kExitBadJob);
  CHECK(fs::is_fifo(fs::symlink_status(fifo)));
  // No temporary is left behind, and regular files are still replaced.
  for (const auto& e : fs::directory_iterator(dir)) CHECK_FALSE(is_temporary_name(e.path().filename().string()));
  write_text_atomic((dir / "plain.txt").string(), "a");
  write_text_atomic((dir / "plain.txt").string(), "b");
  CHECK(read_file_bytes((dir / "plain.txt").string()) == "b");
  const auto named = thrown([&] { check_output_target(fifo.string(), "report merge -o"); });
  CHECK(named.second == "report merge -o " + fifo.string() + ": exists and is a FIFO, not a regular file: refusing to replace it");
}

TEST_CASE("read_file_bytes refuses a folder by name (exit 2)") {
  const fs::path dir = fresh_dir("core-target-read");
  const auto [code, message] = thrown([&] { read_file_bytes(dir.string()); });
  CHECK(code == kExitBadJob);
  CHECK(message == dir.string() + ": is a folder, not a file");
}
