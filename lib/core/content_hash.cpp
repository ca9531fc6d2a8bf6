#include "core/content_hash.hpp"

#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace deform {
namespace {
constexpr uint64_t kP1 = 0x9E3779B185EBCA87ull, kP2 = 0xC2B2AE3D27D4EB4Full, kP3 = 0x165667B19E3779F9ull;
inline uint64_t rotl(uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
inline uint64_t round1(uint64_t acc, uint64_t in) { return rotl(acc + in * kP2, 31) * kP1; }
inline uint64_t load64(const unsigned char* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
}  // namespace

void ContentHash::mix_block(const unsigned char* p) {
  for (int i = 0; i < 4; ++i) lanes_[i] = round1(lanes_[i], load64(p + 8 * i));
}

ContentHash& ContentHash::add(const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  total_ += bytes;
  if (tail_len_ > 0) {
    const size_t take = std::min(bytes, 32 - tail_len_);
    std::memcpy(tail_ + tail_len_, p, take);
    tail_len_ += take;
    p += take;
    bytes -= take;
    if (tail_len_ < 32) return *this;
    mix_block(tail_);
    tail_len_ = 0;
  }
  while (bytes >= 32) {
    mix_block(p);
    p += 32;
    bytes -= 32;
  }
  std::memcpy(tail_, p, bytes);
  tail_len_ = bytes;
  return *this;
}

ContentHash& ContentHash::add(std::string_view s) {
  add(static_cast<int64_t>(s.size()));
  return add(s.data(), s.size());
}
ContentHash& ContentHash::add(double v) { return add(&v, sizeof v); }
ContentHash& ContentHash::add(int64_t v) { return add(&v, sizeof v); }

ContentHash& ContentHash::add_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path, "cannot open file");
  unsigned char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) add(buf, n);
  const bool err = std::ferror(f);
  std::fclose(f);
  if (err) throw InputError(path, "cannot read file");
  return *this;
}

namespace {
uint64_t avalanche(uint64_t h) {
  h ^= h >> 33;
  h *= kP2;
  h ^= h >> 29;
  h *= kP3;
  h ^= h >> 32;
  return h;
}
}  // namespace

uint64_t ContentHash::value() const {
  uint64_t h = rotl(lanes_[0], 1) + rotl(lanes_[1], 7) + rotl(lanes_[2], 12) + rotl(lanes_[3], 18);
  h ^= total_ * kP3;
  for (size_t i = 0; i < tail_len_; ++i) h = rotl(h ^ (tail_[i] * kP1), 11) * kP2;
  return avalanche(h);
}

std::string ContentHash::wide_hex() const {
  uint64_t tail = total_ * kP3;
  for (size_t i = 0; i < tail_len_; ++i) tail = rotl(tail ^ (tail_[i] * kP1), 11) * kP2;
  std::string out;
  char buf[17];
  for (int i = 0; i < 4; ++i) {
    const uint64_t h = avalanche(lanes_[i] ^ rotl(lanes_[(i + 1) % 4], 23) ^ rotl(tail + kP1 * uint64_t(i + 1), 17 * i + 5));
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    out += buf;
  }
  return out;
}

std::string ContentHash::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(value()));
  return buf;
}

uint64_t hash_bytes(const void* data, size_t bytes) { return ContentHash().add(data, bytes).value(); }

}  // namespace deform
