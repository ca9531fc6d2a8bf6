#pragma once
// Every output is written to a temporary name in its target folder and renamed into place, so that a
// killed farm task leaves no half-written frame (docs/DESIGN.md section 4). Temporaries are named
// `.NAME.tmp-PID-N` and hold an flock() while they are written: a stop signal removes the process's
// own (remove_pending_temporaries), and the next run removes those of dead processes
// (sweep_stale_temporaries); the lock tells a dead writer from a live one on another farm node.
#include <functional>
#include <string>

namespace deform {

/// Write `path` atomically: `write(tmp)` fills a temporary file in the same folder (created if
/// missing), which is then renamed onto `path`. If `write` throws, the temporary is removed and the
/// exception propagates; `path` is untouched.
///
/// @param path   final file name
/// @param write  callback that writes the whole file to the temporary name it is given
/// @throws RuntimeFailure if the folder cannot be created or the rename fails
void write_file_atomic(const std::string& path, const std::function<void(const std::string& tmp)>& write);

/// Like write_file_atomic, but never replaces an existing `path`: when another process put a file
/// there first (two farm tasks racing on one cache entry), the temporary is dropped and the winner's
/// file kept. The file is created with link(2), atomic on one file system as rename is.
///
/// @return true if this call created `path`, false if a file was already there
/// @throws RuntimeFailure if the folder cannot be created or the file cannot be placed
bool write_file_atomic_if_absent(const std::string& path, const std::function<void(const std::string& tmp)>& write);

/// Write `bytes` to `path` atomically (see write_file_atomic).
void write_text_atomic(const std::string& path, const std::string& bytes);

/// Write `bytes` to `path` atomically unless a file is already there (see write_file_atomic_if_absent).
bool write_text_atomic_if_absent(const std::string& path, const std::string& bytes);

/// What an existing `path` is when an output must not replace it: "a folder", "a FIFO", "a device
/// node", "a socket" (a symbolic link is followed); empty when `path` is missing or a regular file.
/// The rename of the atomic writers would put a regular file in its place (as root, over /dev/full).
std::string non_regular_file_kind(const std::string& path);

/// Refuse an output `path` that exists and is not a regular file (non_regular_file_kind). Every
/// atomic writer calls it before it writes; callers that know the field or option the path comes
/// from call it earlier, before any work, to name it.
///
/// @param path  the output file
/// @param what  where the path comes from, e.g. "export -o"; empty = not known
/// @throws InputError (exit 2) naming `what` and the path
void check_output_target(const std::string& path, const std::string& what = "");

/// Read a whole file into a string. @throws InputError naming the file if it cannot be read or is a
/// folder.
std::string read_file_bytes(const std::string& path);

/// Create `dir` and its parents if missing. @throws RuntimeFailure
void make_directories(const std::string& dir);

/// Remove the temporaries this process is writing now. Called by the stop-signal handler thread just
/// before it ends the process: writers stay blocked from then on, so no temporary is renamed after.
/// Never returns to a writer; not async-signal-safe (call it from a thread, not a signal handler).
void remove_pending_temporaries();

/// Remove the temporaries `.NAME.tmp-PID-N` in `dir` left by killed runs: those whose PID is not a
/// live process here and whose lock no process holds (a writer on another node keeps its lock).
///
/// @param dir  folder to sweep (not recursive); a missing folder is not an error
/// @return     the number of files removed
int sweep_stale_temporaries(const std::string& dir);

/// True if `name` (a file name, no folder) has the form of a temporary: `.NAME.tmp-PID-N`.
/// @param pid  if not null, receives PID
bool is_temporary_name(const std::string& name, long* pid = nullptr);

}  // namespace deform
