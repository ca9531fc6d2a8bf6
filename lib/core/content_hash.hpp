#pragma once
// 64-bit content hashes for the stage cache keys (docs/DESIGN.md section 4) and cache-file checksums.
// Not cryptographic: it detects changed inputs and truncated or corrupt files.
#include <cstdint>
#include <string>
#include <string_view>

namespace deform {

/// Incremental 64-bit hash (a 4-lane multiply-rotate mix over 8-byte words, in the style of xxHash64).
class ContentHash {
 public:
  ContentHash& add(const void* data, size_t bytes);
  ContentHash& add(std::string_view s);  ///< adds the length too, so ("ab","c") != ("a","bc")
  ContentHash& add(double v);
  ContentHash& add(int64_t v);
  ContentHash& add_file(const std::string& path);  ///< the file's contents; @throws InputError
  uint64_t value() const;
  std::string hex() const;  ///< 16 lowercase hex digits
  /// The whole state as 256 bits (64 lowercase hex digits): each of the 4 lanes finalised with the
  /// length, the tail and its neighbour. A stage-cache entry stores it in its key record, so that two
  /// keys whose 64-bit value() (the file name) collides are still told apart.
  std::string wide_hex() const;

 private:
  uint64_t lanes_[4] = {0x9E3779B185EBCA87ull, 0xC2B2AE3D27D4EB4Full, 0x165667B19E3779F9ull,
                        0x85EBCA77C2B2AE63ull};
  uint64_t total_ = 0;
  unsigned char tail_[32] = {};
  size_t tail_len_ = 0;
  void mix_block(const unsigned char* p);
};

/// One-shot hash of a byte buffer.
uint64_t hash_bytes(const void* data, size_t bytes);

}  // namespace deform
