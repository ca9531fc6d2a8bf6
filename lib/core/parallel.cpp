#include "core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace deform {
namespace {
int g_threads = 0;
thread_local bool t_in_worker = false;  // nested parallel calls run serially

struct WorkerScope {
  bool saved = t_in_worker;
  WorkerScope() { t_in_worker = true; }
  ~WorkerScope() { t_in_worker = saved; }
};
}  // namespace

void set_thread_count(int threads) { g_threads = threads < 0 ? 0 : threads; }

int thread_count() {
  if (g_threads > 0) return g_threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

void parallel_for(long n, long grain, const std::function<void(long, long)>& body) {
  if (n <= 0) return;
  grain = std::max(1L, grain);
  const long max_chunks = (n + grain - 1) / grain;
  const long threads = t_in_worker ? 1 : std::min<long>(thread_count(), max_chunks);
  if (threads <= 1) {
    body(0, n);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  auto run = [&](long t) {
    const long b = n * t / threads, e = n * (t + 1) / threads;
    WorkerScope scope;
    try {
      body(b, e);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  for (long t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void parallel_tasks(long n, const std::function<void(long)>& task) {
  if (n <= 0) return;
  const long threads = t_in_worker ? 1 : std::min<long>(thread_count(), n);
  if (threads <= 1) {
    for (long i = 0; i < n; ++i) task(i);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  std::atomic<long> next{0};
  auto worker = [&] {
    WorkerScope scope;
    for (long i; (i = next.fetch_add(1)) < n;) {
      try {
        task(i);
      } catch (...) {
        errors[static_cast<size_t>(i)] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (long t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace deform
