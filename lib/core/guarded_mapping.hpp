#pragma once
// Read-only file mappings that a file truncated in place cannot crash (issue 17). A stage-cache
// entry is mapped and its matrices are used as views for the whole run (a warm task copies
// nothing); a mapped file that shrinks under the task (a user's `truncate`, a full disk on a network
// share) raises SIGBUS at the next read of a page past its new end, at any moment of any frame.
//
// Why a handler, and why this one is sound: checking the size after mapping misses a file that
// shrinks later; MAP_POPULATE + mlock does not stop truncation from dropping the pages from every
// mapping; reading the file into memory instead cannot fault but costs a copy into freshly faulted
// pages (measured 990 ms against 40 ms for a 150 MB entry on the farm's VMs, scripts/bench/
// bench_blob_load), which would undo the warm task's start. So the mappings are guarded: a SIGBUS
// whose address lies in a guarded mapping replaces that whole mapping by zero pages (mmap MAP_FIXED,
// one system call, done in the handler) and marks it lost; the faulting read is restarted and reads
// zeros, as does every later read. Zeros are safe to compute with (every index of a loaded entry
// was range-checked, and 0 is in every range; sizes live outside the mapping), and never reach an
// output: every atomic write (frames, reports, cache entries) checks, before placing its file, that
// no guarded mapping was lost, and fails naming the file (RuntimeFailure: exit 1). A SIGBUS anywhere
// else gets the previous action (the default: the process dies as before).
#include <cstddef>
#include <memory>
#include <string>

namespace deform {

/// Map the first `size` bytes of the open file `fd` read-only (MAP_PRIVATE | MAP_POPULATE), guarded.
/// @param path  the file's name, for the error if it shrinks
/// @param slot  set to the mapping's slot (for guarded_mapping_lost and dismiss_guarded_mapping)
/// @return the mapping, unmapped when the last owner goes; nullptr if no slot is free or mmap failed
///         (the caller reads the file instead)
std::shared_ptr<const void> map_guarded(int fd, size_t size, const std::string& path, int* slot);

/// Whether the mapping in `slot` lost its file since map_guarded.
bool guarded_mapping_lost(int slot);

/// Forget the loss of the mapping in `slot`: nothing used its contents (a load that failed and
/// drops the mapping), so nothing computed from zeros can reach an output.
void dismiss_guarded_mapping(int slot);

/// @throws RuntimeFailure naming the file if a guarded mapping lost its file while in use (its
///         contents since read as zeros)
void check_guarded_mappings();

}  // namespace deform
