#include "stage_cache/stage_cache.hpp"

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/version.hpp"

namespace fs = std::filesystem;

namespace deform {

namespace {

/// The inputs' key with what every stage adds: the tool version, the stage's name and revision.
ContentHash full_key(const StageId& stage, const ContentHash& key) {
  ContentHash k = key;
  k.add(std::string_view(version()));
  k.add(std::string_view(stage.name));
  k.add(static_cast<int64_t>(stage.revision));
  return k;
}

/// The value of line `name: value` of a key record ("" if absent).
std::string record_field(const std::string& record, const std::string& name) {
  const std::string lines = "\n" + record, tag = "\n" + name + ": ";
  const size_t at = lines.find(tag);
  if (at == std::string::npos) return "";
  const size_t from = at + tag.size();
  return lines.substr(from, lines.find('\n', from) - from);
}

/// Why a stored key record is not `expected`, or "": the first of stage, revision, version and key
/// that differs, with both values.
std::string key_misfit(const std::string& stored, const std::string& expected) {
  if (stored.empty()) return "it carries no key (written before entries stored their key)";
  for (const char* field : {"stage", "revision", "version", "key"}) {
    const std::string have = record_field(stored, field), want = record_field(expected, field);
    if (have != want) {
      std::string why = std::string("it holds the entry of another key: ") + field + " " + (have.empty() ? "(none)" : have) +
                        ", expected " + want;
      if (std::string inputs = record_field(stored, "inputs"); !inputs.empty()) why += "; its inputs: " + inputs;
      return why;
    }
  }
  return "";
}

}  // namespace

std::string StageCache::file_for(const StageId& stage, const ContentHash& key) const {
  return (fs::path(dir_) / (std::string(stage.name) + "-" + full_key(stage, key).hex() + ".deformcache")).string();
}

std::string StageCache::key_record(const StageId& stage, const ContentHash& key, const std::string& description) {
  std::string inputs = description;  // one line
  std::replace(inputs.begin(), inputs.end(), '\n', ' ');
  return std::string("stage: ") + stage.name + "\nrevision: " + std::to_string(stage.revision) + "\nversion: " +
         version() + "\nkey: " + full_key(stage, key).wide_hex() + "\ninputs: " + inputs + "\n";
}

Blob StageCache::get_or_compute(const StageId& stage, const ContentHash& key, const std::string& inputs,
                                const std::function<Blob()>& compute, const BlobCheck& check) {
  if (dir_.empty()) {
    ++stats_.misses;
    return compute();
  }
  const std::string file = file_for(stage, key);
  const std::string record = key_record(stage, key, inputs);
  Blob blob;
  std::string why;
  switch (blob.load_file(file, &why)) {
    case BlobLoad::kOk: {
      // The key first: an entry of another job can fit every shape check and still be wrong.
      if (const std::string other = key_misfit(blob.key(), record); !other.empty()) {
        ++stats_.mismatched;
        ++stats_.other_key;
        log_warning("cache file " + file + " is not this job's entry (" + other + "); recomputing " + stage.name);
        break;
      }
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
    case BlobLoad::kOtherFormat:
      ++stats_.mismatched;
      ++stats_.other_key;
      log_warning("cache file " + file + " was written in another cache format (" + why + "); recomputing " + stage.name);
      break;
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
  blob.set_key(record);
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
