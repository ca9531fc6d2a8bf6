#pragma once
// The memory a run may plan for (`--max-memory`): parsed from the command line, or by default a
// share of what the machine (or the cgroup a farm scheduler put the task in) has.
#include <string>

namespace deform {

/// Bytes of a size such as "2G", "512M", "1.5GiB", "800MB", "4000000000" (K, M, G, T: powers of
/// 1024, with or without a trailing "B" or "iB"); -1 if the text is no positive size.
double parse_memory_size(const std::string& text);

/// Physical memory, or the cgroup's limit when it is lower (cgroup v2 memory.max, v1
/// memory.limit_in_bytes: a Slurm task with --mem sees its allocation, not the node's memory).
double available_memory_bytes();

/// The default --max-memory: half of available_memory_bytes(), leaving the rest to the page cache,
/// the images and the other tasks of the node.
double default_memory_budget();

/// The process's --max-memory in bytes (like set_thread_count, a setting of the run: outputs do not
/// depend on it). 0 = default_memory_budget().
void set_memory_budget(double bytes);
double memory_budget();

}  // namespace deform
