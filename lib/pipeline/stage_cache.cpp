#include "pipeline/stage_cache.hpp"

#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/version.hpp"

namespace fs = std::filesystem;

namespace deform {

std::string StageCache::file_for(const std::string& stage, const ContentHash& key) const {
  ContentHash k = key;
  k.add(std::string_view(version()));
  k.add(std::string_view(stage));
  return (fs::path(dir_) / (stage + "-" + k.hex() + ".deformcache")).string();
}

Blob StageCache::get_or_compute(const std::string& stage, const ContentHash& key,
                                const std::function<Blob()>& compute) {
  if (dir_.empty()) {
    ++stats_.misses;
    return compute();
  }
  const std::string file = file_for(stage, key);
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) {
    Blob blob;
    std::string bytes;
    try {
      bytes = read_file_bytes(file);
    } catch (const Error&) {
    }
    if (blob.deserialize(bytes)) {
      ++stats_.hits;
      log_verbose("cache hit: " + file);
      return blob;
    }
    ++stats_.corrupt;
    log_warning("cache file " + file + " is corrupt or truncated; recomputing " + stage);
  }
  ++stats_.misses;
  const bool replace = fs::exists(file, ec);  // a corrupt entry is replaced; a missing one is created only once
  Blob blob = compute();
  // Atomic: a farm task reading the cache never sees a half-written file from another task. Two
  // tasks racing on one entry both compute it; the first to place it wins, the other keeps its file.
  if (replace || write_text_atomic_if_absent(file, blob.serialize())) {
    if (replace) write_text_atomic(file, blob.serialize());
    log_verbose("cache store: " + file);
  } else {
    log_verbose("cache: another task stored " + file + " first; kept");
  }
  return blob;
}

}  // namespace deform
