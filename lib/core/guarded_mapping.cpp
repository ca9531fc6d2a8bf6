// Guarded read-only mappings (guarded_mapping.hpp).
#include "core/guarded_mapping.hpp"

#include <signal.h>
#include <sys/mman.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>

#include "core/error.hpp"

namespace deform {
namespace {

// A fixed table, so that the signal handler reads it without locks or allocation. A slot is free,
// being claimed, live (guarded), lost (sticky: its results must not be placed), or lost and
// dismissed. 64 live mappings are far more than a run holds (one per cached stage); with none free
// the caller reads the file.
enum SlotState : int { kFree = 0, kClaimed, kLive, kLost, kDismissed };
struct Slot {
  std::atomic<uintptr_t> begin{0};
  std::atomic<size_t> length{0};
  std::atomic<int> state{kFree};
  char path[1024] = {};
};
constexpr int kSlots = 64;
Slot g_slots[kSlots];
struct sigaction g_previous;
std::once_flag g_installed;

void on_sigbus(int sig, siginfo_t* info, void* context) {
  const auto addr = reinterpret_cast<uintptr_t>(info->si_addr);
  for (Slot& s : g_slots) {
    if (s.state.load() != kLive && s.state.load() != kLost) continue;
    const uintptr_t b = s.begin.load();
    const size_t n = s.length.load();
    if (b == 0 || addr < b || addr >= b + n) continue;
    // The whole mapping, not the page: the rest of the file is gone or going too, and one call
    // ends the faults. MAP_FIXED replaces the pages atomically; the faulting read restarts.
    ::mmap(reinterpret_cast<void*>(b), n, PROT_READ, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
    int live = kLive;
    s.state.compare_exchange_strong(live, kLost);
    return;
  }
  // Not ours: the previous action, by restoring it; the faulting instruction faults again.
  ::sigaction(SIGBUS, &g_previous, nullptr);
  (void)sig;
  (void)context;
}

void install_handler() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_sigaction = on_sigbus;
  sa.sa_flags = SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGBUS, &sa, &g_previous);
}

}  // namespace

std::shared_ptr<const void> map_guarded(int fd, size_t size, const std::string& path, int* slot) {
  std::call_once(g_installed, install_handler);
  int index = -1;
  for (int i = 0; i < kSlots && index < 0; ++i) {
    int free = kFree;
    if (g_slots[i].state.compare_exchange_strong(free, kClaimed)) index = i;
  }
  if (index < 0) return nullptr;
  Slot& s = g_slots[index];
  // MAP_POPULATE: the checksum reads every page next; populating up front costs one kernel call
  // instead of one minor fault per 4 KB page.
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  if (map == MAP_FAILED) {
    s.state.store(kFree);
    return nullptr;
  }
  std::strncpy(s.path, path.c_str(), sizeof s.path - 1);
  s.begin.store(reinterpret_cast<uintptr_t>(map));
  s.length.store(size);
  s.state.store(kLive);
  *slot = index;
  return std::shared_ptr<const void>(map, [index, size](const void* q) {
    Slot& t = g_slots[index];
    t.begin.store(0);
    t.length.store(0);
    ::munmap(const_cast<void*>(q), size);
    // A lost mapping stays lost (its results may still be in flight); the slot is not reused.
    int state = t.state.load();
    if (state == kLive || state == kDismissed) t.state.store(kFree);
  });
}

bool guarded_mapping_lost(int slot) { return g_slots[slot].state.load() == kLost; }

void dismiss_guarded_mapping(int slot) {
  int lost = kLost;
  g_slots[slot].state.compare_exchange_strong(lost, kDismissed);
}

void check_guarded_mappings() {
  for (const Slot& s : g_slots)
    if (s.state.load() == kLost)
      throw RuntimeFailure(std::string("cache file ") + s.path +
                           " was truncated or overwritten in place while this task used it (its mapped pages are "
                           "gone); nothing computed since is written: rerun the task");
}

}  // namespace deform
