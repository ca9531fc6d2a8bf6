#pragma once
// The stage cache (docs/DESIGN.md section 4): a stage's result is stored as a checksummed Blob in a file
// named by a content hash of its inputs (file contents, not paths), parameters, the tool version and
// the stage's algorithm revision (stage_revisions.hpp), so farm tasks for different frame
// chunks reuse one precompute. An entry is used only if it is intact (checksum), readable, and fits
// the job (the caller's check: every matrix's type, shape against the data, finiteness); anything
// else is reported and recomputed, never trusted.
//
// The file name is not trusted either: each entry stores its full key in its key record (Blob::key):
// stage name, stage revision, tool version, the key's 256-bit hash (ContentHash::wide_hex, of which
// the file name's 16 hex digits are another digest) and a short description of the inputs. A load
// compares the first four with this job's; an entry of another key copied over this one's file, one
// of a stale revision, or one of an older blob format is reported naming the file and recomputed.
#include <functional>
#include <string>

#include "core/blob.hpp"
#include "core/content_hash.hpp"
#include "stage_cache/stage_revisions.hpp"

namespace deform {

struct CacheStats {
  int hits = 0, misses = 0, corrupt = 0, mismatched = 0, unreadable = 0;
  int other_key = 0;  ///< intact entries of another key, revision, version or blob format (also counted mismatched)
};

/// Checks a loaded blob against the job: "" if it fits, else why not (named in the warning).
using BlobCheck = std::function<std::string(const Blob&)>;

class StageCache {
 public:
  /// @param dir  cache folder; empty disables caching (every stage recomputes)
  explicit StageCache(std::string dir) : dir_(std::move(dir)) {}

  /// The cache file of `stage` for inputs hashed into `key` (version and revision added here).
  std::string file_for(const StageId& stage, const ContentHash& key) const;

  /// The key record an entry of `stage` for `key` stores (and a load expects): lines `stage:`,
  /// `revision:`, `version:`, `key:` (256-bit hash of key, version, stage and revision), then
  /// `inputs:` with `inputs` (descriptive only, not compared).
  static std::string key_record(const StageId& stage, const ContentHash& key, const std::string& inputs);

  /// Load the stage's blob if a valid one is cached, else run `compute`, store and return its result.
  /// The returned blob of a hit maps the file (no copy; see core/blob.hpp).
  /// @param stage    stage name and algorithm revision, e.g. kSkeletalFieldsStage
  /// @param key      hash of everything the result depends on
  /// @param inputs   a short description of the inputs (counts, parameters; no paths) for the key record
  /// @param compute  produces the blob on a miss
  /// @param check    validates a loaded blob (shapes, types, finiteness); a mismatch recomputes
  Blob get_or_compute(const StageId& stage, const ContentHash& key, const std::string& inputs,
                      const std::function<Blob()>& compute, const BlobCheck& check = {});

  const CacheStats& stats() const { return stats_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  CacheStats stats_;
};

}  // namespace deform
