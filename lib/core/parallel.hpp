#pragma once
// Deterministic data parallelism: work is split into fixed index ranges, each range written by one
// thread, so results never depend on the thread count (no parallel reductions in floating point).
#include <functional>

namespace deform {

/// Number of worker threads used by parallel_for (default: hardware concurrency). 0 = default.
void set_thread_count(int threads);
int thread_count();

/// Call `body(begin, end)` over [0, n) split into contiguous chunks of at least `grain` items,
/// on up to thread_count() threads. Each index is visited exactly once. Exceptions in a chunk are
/// rethrown in the caller (the first by chunk order).
void parallel_for(long n, long grain, const std::function<void(long begin, long end)>& body);

/// Run `task(i)` for every i in [0, n) on up to thread_count() threads, each thread taking the next
/// index when it finishes one (for independent jobs of uneven cost, such as frames). Inside a task,
/// parallel_for and parallel_tasks run serially, so nesting never oversubscribes the cores.
/// Exceptions are rethrown in the caller (the one of the lowest index).
void parallel_tasks(long n, const std::function<void(long i)>& task);

}  // namespace deform
