#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "core/error.hpp"
#include "core/guarded_mapping.hpp"

namespace fs = std::filesystem;

namespace deform {
namespace {

// The temporaries being written, by name, with the descriptor that holds their lock. One mutex
// orders creation and rename against remove_pending_temporaries.
std::mutex g_pending_mutex;
std::map<std::string, int>& pending() {
  static std::map<std::string, int> m;
  return m;
}
bool g_stopping = false;

// Creates the temporary exclusively and locks it, registered as pending.
void create_temporary(const std::string& tmp) {
  std::lock_guard<std::mutex> lock(g_pending_mutex);
  if (g_stopping) for (;;) ::pause();  // the process is ending: write nothing more
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    throw RuntimeFailure("cannot create " + tmp + ": " + std::strerror(err));
  }
  ::flock(fd, LOCK_EX | LOCK_NB);  // best effort: a file system without locks still works
  pending()[tmp] = fd;
}

// Unregisters the temporary and closes its lock; `place` (rename or link) runs under the mutex, so
// a stop signal either sees the temporary pending (and removes it) or the file already in place.
int finish_temporary(const std::string& tmp, const std::function<int()>& place) {
  std::lock_guard<std::mutex> lock(g_pending_mutex);
  if (g_stopping) for (;;) ::pause();
  const int err = place ? (place() == 0 ? 0 : errno) : 0;
  auto it = pending().find(tmp);
  if (it != pending().end()) {
    ::close(it->second);
    pending().erase(it);
  }
  return err;
}

std::string temporary_name(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Hidden temporary in the target folder: the rename is atomic on one file system, and a farm's
  // output scanner does not pick up `.name.tmp-PID-N`.
  return (target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
                                  std::to_string(counter++)))
      .string();
}

// Writes the temporary of `path`, then `place`s it; returns place's errno (0 on success).
int write_then_place(const std::string& path, const std::function<void(const std::string&)>& write,
                     const std::function<int(const std::string& tmp)>& place) {
  const fs::path target(path);
  check_output_target(path);
  make_directories(target.parent_path().string());
  const std::string tmp = temporary_name(target);
  create_temporary(tmp);
  try {
    write(tmp);
    // Nothing computed from a cache mapping whose file was truncated under the task (its pages
    // read as zeros since) is placed: core/guarded_mapping.hpp.
    check_guarded_mappings();
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    finish_temporary(tmp, nullptr);
    throw;
  }
  return finish_temporary(tmp, [&] { return place(tmp); });
}

}  // namespace

void make_directories(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure("cannot create folder " + dir + ": " + ec.message());
}

std::string non_regular_file_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";  // missing (or a dangling link): nothing to replace
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "a device node";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "a special file";
}

void check_output_target(const std::string& path, const std::string& what) {
  const std::string kind = non_regular_file_kind(path);
  if (kind.empty()) return;
  throw InputError(what.empty() ? path : what + " " + path,
                   "exists and is " + kind + ", not a regular file: refusing to replace it");
}

void write_file_atomic(const std::string& path, const std::function<void(const std::string&)>& write) {
  std::string failed_tmp;
  const int err = write_then_place(path, write, [&](const std::string& tmp) {
    if (std::rename(tmp.c_str(), path.c_str()) == 0) return 0;
    const int rename_err = errno;
    ::unlink(tmp.c_str());
    failed_tmp = tmp;
    errno = rename_err;
    return -1;
  });
  // The message names the rename's own errno, saved before the clean-up (unlink) could change it.
  if (err != 0)
    throw RuntimeFailure("cannot move " + failed_tmp + " into place as " + path + ": " + std::strerror(err));
}

bool write_file_atomic_if_absent(const std::string& path, const std::function<void(const std::string&)>& write) {
  bool existed = false;
  const int err = write_then_place(path, write, [&](const std::string& tmp) {
    int r = ::link(tmp.c_str(), path.c_str());
    int link_err = errno;
    if (r != 0 && (link_err == EPERM || link_err == EOPNOTSUPP || link_err == EMLINK ||
                   link_err == ENOSYS)) {
      // A file system without hard links: fall back to rename (the last writer wins; the entries
      // racing here are equal, so the result is the same).
      r = std::rename(tmp.c_str(), path.c_str());
      link_err = errno;
      if (r == 0) return 0;
    }
    ::unlink(tmp.c_str());
    if (r != 0 && link_err == EEXIST) {
      existed = true;
      return 0;
    }
    errno = link_err;
    return r;
  });
  if (err != 0) throw RuntimeFailure("cannot place " + path + ": " + std::strerror(err));
  return !existed;
}

void write_text_atomic(const std::string& path, const std::string& bytes) {
  write_file_atomic(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw RuntimeFailure("cannot write " + path);
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool ok = (n == bytes.size()) & (std::fclose(f) == 0);
    if (!ok) throw RuntimeFailure("cannot write " + path + " (disk full?)");
  });
}

bool write_text_atomic_if_absent(const std::string& path, const std::string& bytes) {
  return write_file_atomic_if_absent(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw RuntimeFailure("cannot write " + path);
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool ok = (n == bytes.size()) & (std::fclose(f) == 0);
    if (!ok) throw RuntimeFailure("cannot write " + path + " (disk full?)");
  });
}

std::string read_file_bytes(const std::string& path) {
  // One sized fread: a mesh or a cache file is read in a single pass, no stream copies.
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "is a folder, not a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "cannot open file");
  std::string bytes;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) bytes.resize(static_cast<size_t>(size));
    std::rewind(f);
  }
  const size_t n = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
  const bool bad = std::ferror(f) || n != bytes.size();
  std::fclose(f);
  if (bad) throw InputError(path, "cannot read file");
  return bytes;
}

void remove_pending_temporaries() {
  g_pending_mutex.lock();  // held until the process ends: no writer creates or renames after this
  g_stopping = true;
  for (const auto& [tmp, fd] : pending()) {
    ::unlink(tmp.c_str());
    ::close(fd);
  }
  pending().clear();
}

bool is_temporary_name(const std::string& name, long* pid) {
  // `.` NAME `.tmp-` PID `-` N, NAME non-empty, PID and N decimal.
  if (name.size() < 9 || name[0] != '.') return false;
  const size_t at = name.rfind(".tmp-");
  if (at == std::string::npos || at < 2) return false;
  const size_t dash = name.find('-', at + 5);
  if (dash == std::string::npos || dash == at + 5 || dash + 1 >= name.size()) return false;
  for (size_t i = at + 5; i < name.size(); ++i)
    if (i != dash && (name[i] < '0' || name[i] > '9')) return false;
  if (pid) *pid = std::stol(name.substr(at + 5, dash - at - 5));
  return true;
}

int sweep_stale_temporaries(const std::string& dir) {
  int removed = 0;
  std::error_code ec;
  fs::directory_iterator it(dir.empty() ? fs::path(".") : fs::path(dir), ec);
  if (ec) return 0;
  for (const auto& entry : it) {
    long pid = 0;
    const std::string name = entry.path().filename().string();
    if (!is_temporary_name(name, &pid)) continue;
    // A live PID here may be a writer (or a reused PID): leave it. A dead PID may still be a live
    // writer on another node sharing the folder: its flock() says so.
    if (pid == ::getpid() || pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) continue;
    const int fd = ::open(entry.path().c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    const bool unlocked = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (unlocked && ::unlink(entry.path().c_str()) == 0) ++removed;
    ::close(fd);
  }
  return removed;
}

}  // namespace deform
