#pragma once
// The stage cache (DESIGN.md section 4): a stage's result is stored as a checksummed Blob in a file
// named by a content hash of its inputs (file contents, not paths), parameters and the tool version,
// so farm tasks for different frame chunks reuse one precompute. A corrupt or truncated file fails
// its checksum and is recomputed, never trusted.
#include <functional>
#include <string>

#include "core/blob.hpp"
#include "core/content_hash.hpp"

namespace deform {

struct CacheStats {
  int hits = 0, misses = 0, corrupt = 0;
};

class StageCache {
 public:
  /// @param dir  cache folder; empty disables caching (every stage recomputes)
  explicit StageCache(std::string dir) : dir_(std::move(dir)) {}

  /// The cache file of `stage` for inputs hashed into `key` (the version is added here).
  std::string file_for(const std::string& stage, const ContentHash& key) const;

  /// Load the stage's blob if a valid one is cached, else run `compute`, store and return its result.
  /// @param stage    stage name, e.g. "skeletal-precompute"
  /// @param key      hash of everything the result depends on
  /// @param compute  produces the blob on a miss
  Blob get_or_compute(const std::string& stage, const ContentHash& key, const std::function<Blob()>& compute);

  const CacheStats& stats() const { return stats_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  CacheStats stats_;
};

}  // namespace deform
