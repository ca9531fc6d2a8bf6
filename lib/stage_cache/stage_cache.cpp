#include "stage_cache/stage_cache.hpp"

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/version.hpp"

namespace fs = std::filesystem;

namespace deform {

std::string StageCache::file_for(const StageId& stage, const ContentHash& key) const {
  ContentHash k = key;
  k.add(std::string_view(version()));
  k.add(std::string_view(stage.name));
  k.add(static_cast<int64_t>(stage.revision));
  return (fs::path(dir_) / (std::string(stage.name) + "-" + k.hex() + ".deformcache")).string();
}

Blob StageCache::get_or_compute(const StageId& stage, const ContentHash& key, const std::function<Blob()>& compute,
                                const BlobCheck& check) {
  if (dir_.empty()) {
    ++stats_.misses;
    return compute();
  }
  const std::string file = file_for(stage, key);
  Blob blob;
  std::string why;
  switch (blob.load_file(file, &why)) {
    case BlobLoad::kOk: {
      const std::string misfit = check ? check(blob) : std::string();
      if (misfit.empty()) {
        ++stats_.hits;
        log_verbose("cache hit: " + file);
        return blob;
      }
      ++stats_.mismatched;
      log_warning("cache file " + file + " does not fit the job (" + misfit + "); recomputing " + stage.name);
      break;
    }
    case BlobLoad::kMissing:
      break;
    case BlobLoad::kUnreadable:
      ++stats_.unreadable;
      log_warning("cache file " + file + " is unreadable (" + why + "); recomputing " + stage.name);
      break;
    case BlobLoad::kCorrupt:
      ++stats_.corrupt;
      log_warning("cache file " + file + " is corrupt or truncated; recomputing " + stage.name);
      break;
  }
  ++stats_.misses;
  std::error_code ec;
  const bool replace = fs::exists(file, ec);  // a corrupt entry is replaced; a missing one is created only once
  blob = compute();
  // Atomic: a farm task reading the cache never sees a half-written file from another task (and a
  // reader's mapping of the old file stays valid: the rename replaces the name, not the inode). Two
  // tasks racing on one entry both compute it; the first to place it wins, the other keeps its file.
  // A failed store (a full disk, a directory in the way) costs the next task a recompute, not this
  // run its result.
  // Streamed: a serialized copy of a multi-GB coordinate matrix would double the precompute's peak.
  const auto store = [&blob](const std::string& tmp) { blob.write_file(tmp); };
  try {
    if (replace) {
      write_file_atomic(file, store);
      log_verbose("cache store: " + file);
    } else if (write_file_atomic_if_absent(file, store)) {
      log_verbose("cache store: " + file);
    } else {
      log_verbose("cache: another task stored " + file + " first; kept");
    }
  } catch (const Error& e) {
    log_warning(std::string("could not store the cache entry: ") + e.what());
  }
  return blob;
}

}  // namespace deform
