#include <catch2/catch.hpp>

#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "support/scratch.hpp"

namespace fs = std::filesystem;
using namespace deform;
using deform_test::ScratchDir;

namespace {
// A PID that was a process a moment ago and is dead now.
long dead_pid() {
  const pid_t p = fork();
  if (p == 0) _exit(0);
  waitpid(p, nullptr, 0);
  return p;
}
void touch(const fs::path& p) { std::ofstream(p) << "partial"; }
}  // namespace

TEST_CASE("a failed rename names its own error, not the clean-up's (\": Success\")") {
  const ScratchDir dir("core-rename-error");
  try {
    // A non-empty folder appears where the file goes while it is written (after the writer's check
    // that the target is no folder), so that the rename itself fails.
    write_file_atomic((dir / "target.obj").string(), [&](const std::string& tmp) {
      std::ofstream(tmp) << "v 0 0 0\n";
      fs::create_directories(dir / "target.obj" / "child");
    });
    FAIL("a file was moved onto a folder");
  } catch (const RuntimeFailure& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("into place as " + (dir / "target.obj").string()) != std::string::npos);
    CHECK(m.find("Success") == std::string::npos);
    CHECK(m.find("Is a directory") != std::string::npos);
  }
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename() == "target.obj");  // no temporary left
}

TEST_CASE("temporary names are recognised with their PID") {
  long pid = 0;
  CHECK(is_temporary_name(".human.0001.obj.tmp-1234-7", &pid));
  CHECK(pid == 1234);
  CHECK(is_temporary_name(".skeletal-fields-ab.deformcache.tmp-9-0"));
  CHECK_FALSE(is_temporary_name("human.0001.obj"));
  CHECK_FALSE(is_temporary_name(".tmp-12-3"));
  CHECK_FALSE(is_temporary_name(".a.tmp-12-"));
  CHECK_FALSE(is_temporary_name(".a.tmp-1x-3"));
  CHECK_FALSE(is_temporary_name("a.tmp-12-3"));
}

TEST_CASE("stale temporaries of dead processes are swept; live or locked ones are kept") {
  const ScratchDir dir("core-sweep");
  const long dead = dead_pid();
  const fs::path stale = dir / (".f.obj.tmp-" + std::to_string(dead) + "-0");
  const fs::path mine = dir / (".f.obj.tmp-" + std::to_string(getpid()) + "-0");
  const fs::path parent = dir / (".f.obj.tmp-" + std::to_string(getppid()) + "-1");
  const fs::path locked = dir / (".g.obj.tmp-" + std::to_string(dead) + "-2");  // a writer on another node
  const fs::path plain = dir / "f.obj";
  for (const auto& p : {stale, mine, parent, locked, plain}) touch(p);
  const int fd = ::open(locked.c_str(), O_RDONLY);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX) == 0);
  // flock belongs to the open file: a child process sweeps, so that this process's lock counts as another's.
  const pid_t child = fork();
  if (child == 0) _exit(sweep_stale_temporaries(dir.string()));
  int status = 0;
  waitpid(child, &status, 0);
  ::close(fd);
  CHECK(WEXITSTATUS(status) == 1);
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(mine));
  CHECK(fs::exists(parent));
  CHECK(fs::exists(locked));
  CHECK(fs::exists(plain));
  CHECK(sweep_stale_temporaries((dir / "missing").string()) == 0);
  CHECK(sweep_stale_temporaries(dir.string()) == 1);  // the lock is gone now
  CHECK_FALSE(fs::exists(locked));
}

TEST_CASE("write_file_atomic_if_absent keeps the first file; a failed write leaves nothing") {
  const ScratchDir dir("core-if-absent");
  const std::string f = (dir / "entry").string();
  CHECK(write_text_atomic_if_absent(f, "winner"));
  CHECK_FALSE(write_text_atomic_if_absent(f, "loser"));
  CHECK(read_file_bytes(f) == "winner");
  CHECK_THROWS_AS(write_file_atomic((dir / "x").string(), [](const std::string&) { throw RuntimeFailure("boom"); }),
                  RuntimeFailure);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file();
  CHECK(entries == 1);
}
