#include "core/blob.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/content_hash.hpp"
#include "core/error.hpp"
#include "core/guarded_mapping.hpp"

namespace deform {
namespace {
constexpr char kMagic[8] = {'D', 'F', 'M', 'B', 'L', 'O', 'B', '3'};  // the last byte: format version
constexpr size_t kAlign = 64;  // entry data starts at a multiple of this file offset (SIMD loads)

size_t padded(size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }
void append(std::string& s, const void* p, size_t n) { s.append(static_cast<const char*>(p), n); }

size_t scalar_bytes(char type) {
  switch (type) {
    case 'd': return sizeof(double);
    case 'f': return sizeof(float);
    case 'i': return sizeof(int32_t);
    case 'c': return sizeof(std::complex<double>);
    case 'z': return sizeof(std::complex<float>);
    case 't': return 1;
    default: return 0;
  }
}
const char* type_name(char type) {
  switch (type) {
    case 'd': return "double";
    case 'f': return "float";
    case 'i': return "int32";
    case 'c': return "complex double";
    case 'z': return "complex float";
    case 't': return "text";
    default: return "unknown";
  }
}

// A 64-byte-aligned heap buffer shared by the entries that point into it.
std::shared_ptr<const void> aligned_buffer(const void* src, size_t bytes, char** out) {
  void* p = std::aligned_alloc(kAlign, padded(bytes == 0 ? 1 : bytes));
  if (!p) throw std::bad_alloc();
  if (bytes && src) std::memcpy(p, src, bytes);
  *out = static_cast<char*>(p);
  return std::shared_ptr<const void>(p, [](const void* q) { std::free(const_cast<void*>(q)); });
}

template <typename T>
bool all_finite(const char* data, size_t count) {
  const T* v = reinterpret_cast<const T*>(data);
  bool ok = true;  // no early exit: a branch-free pass the compiler vectorizes
  for (size_t i = 0; i < count; ++i) ok &= std::isfinite(v[i]);
  return ok;
}
}  // namespace

void Blob::put_bytes(const std::string& name, char type, int64_t rows, int64_t cols, const void* data, size_t bytes) {
  Entry e;
  e.type = type;
  e.rows = rows;
  e.cols = cols;
  e.bytes = bytes;
  char* p = nullptr;
  e.storage = aligned_buffer(data, bytes, &p);
  e.data = p;
  entries_[name] = std::move(e);
}

void Blob::put(const std::string& name, const std::string& text) {
  put_bytes(name, 't', static_cast<int64_t>(text.size()), 1, text.data(), text.size());
}

const Blob::Entry& Blob::find(const std::string& name, char type) const {
  auto it = entries_.find(name);
  if (it == entries_.end() || it->second.type != type)
    throw RuntimeFailure("cache entry '" + name + "' is missing or has the wrong type");
  return it->second;
}

std::string Blob::get_text(const std::string& n) const {
  const Entry& e = find(n, 't');
  return std::string(e.data, e.bytes);
}

int64_t Blob::rows(const std::string& name) const {
  auto it = entries_.find(name);
  return it == entries_.end() ? -1 : it->second.rows;
}

std::string Blob::mismatch_of(const std::string& name, char type, int64_t rows, int64_t cols) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) return "entry '" + name + "' is missing";
  const Entry& e = it->second;
  if (e.type != type)
    return "entry '" + name + "' holds " + type_name(e.type) + " values, expected " + type_name(type);
  if ((rows >= 0 && e.rows != rows) || (cols >= 0 && e.cols != cols))
    return "entry '" + name + "' is " + std::to_string(e.rows) + " x " + std::to_string(e.cols) + ", expected " +
           (rows >= 0 ? std::to_string(rows) : "any") + " x " + (cols >= 0 ? std::to_string(cols) : "any");
  bool finite = true;
  if (type == 'd' || type == 'c') finite = all_finite<double>(e.data, e.bytes / sizeof(double));
  if (type == 'f' || type == 'z') finite = all_finite<float>(e.data, e.bytes / sizeof(float));
  if (!finite) return "entry '" + name + "' holds a non-finite value";
  return "";
}

template <typename Sink>
void Blob::emit(Sink& sink) const {
  static const char zeros[kAlign] = {};
  size_t offset = 0;
  auto put = [&](const void* p, size_t n) {
    if (n) sink(p, n);
    offset += n;
  };
  put(kMagic, 8);
  const int64_t key_len = static_cast<int64_t>(key_.size());
  put(&key_len, 8);
  put(key_.data(), key_.size());
  const int64_t count = static_cast<int64_t>(entries_.size());
  put(&count, 8);
  for (const auto& [name, e] : entries_) {
    const int64_t len = static_cast<int64_t>(name.size());
    put(&len, 8);
    put(name.data(), name.size());
    put(&e.type, 1);
    put(&e.rows, 8);
    put(&e.cols, 8);
    const int64_t bytes = static_cast<int64_t>(e.bytes);
    put(&bytes, 8);
    put(zeros, padded(offset) - offset);
    put(e.data, e.bytes);
  }
}

std::string Blob::serialize() const {
  std::string s;
  auto sink = [&s](const void* p, size_t n) { append(s, p, n); };
  emit(sink);
  const uint64_t sum = hash_bytes(s.data(), s.size());
  append(s, &sum, 8);
  return s;
}

void Blob::write_file(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw RuntimeFailure("cannot write " + path + ": " + std::strerror(errno));
  ContentHash sum;
  int err = 0;  // the first failure's errno: later calls would overwrite it
  auto write = [&](const void* p, size_t n) {
    if (err == 0 && std::fwrite(p, 1, n, f) != n) err = errno ? errno : EIO;
  };
  auto sink = [&](const void* p, size_t n) {
    sum.add(p, n);
    write(p, n);
  };
  emit(sink);
  const uint64_t value = sum.value();
  write(&value, 8);
  if (std::fclose(f) != 0 && err == 0) err = errno ? errno : EIO;
  if (err) throw RuntimeFailure("cannot write " + path + ": " + std::strerror(err));
}

bool Blob::parse(const char* s, size_t size, const std::shared_ptr<const void>& storage, bool verified) {
  entries_.clear();
  key_.clear();
  if (size < 32 || std::memcmp(s, kMagic, 8) != 0) return false;
  uint64_t sum;
  std::memcpy(&sum, s + size - 8, 8);
  const size_t body = size - 8;
  if (!verified && hash_bytes(s, body) != sum) return false;
  size_t pos = 8;
  auto read = [&](void* out, size_t n) {
    if (n > body - pos) return false;
    std::memcpy(out, s + pos, n);
    pos += n;
    return true;
  };
  int64_t key_len;
  if (!read(&key_len, 8) || key_len < 0 || static_cast<uint64_t>(key_len) > body - pos) return false;
  std::string key(s + pos, static_cast<size_t>(key_len));
  pos += static_cast<size_t>(key_len);
  int64_t count;
  if (!read(&count, 8) || count < 0) return false;
  for (int64_t i = 0; i < count; ++i) {
    int64_t len;
    if (!read(&len, 8) || len < 0 || static_cast<uint64_t>(len) > body - pos) return false;
    std::string name(s + pos, static_cast<size_t>(len));
    pos += static_cast<size_t>(len);
    Entry e;
    int64_t bytes;
    if (!read(&e.type, 1) || !read(&e.rows, 8) || !read(&e.cols, 8) || !read(&bytes, 8)) return false;
    // The byte count must be exactly rows x cols scalars of the type: sizes that disagree with the
    // data would make every view read past its entry.
    const size_t scalar = scalar_bytes(e.type);
    if (scalar == 0 || bytes < 0 || e.rows < 0 || e.cols < 0) return false;
    if (e.rows > 0 && static_cast<uint64_t>(e.cols) > static_cast<uint64_t>(bytes) / scalar / static_cast<uint64_t>(e.rows))
      return false;
    if (static_cast<uint64_t>(e.rows) * static_cast<uint64_t>(e.cols) * scalar != static_cast<uint64_t>(bytes))
      return false;
    const size_t start = padded(pos);
    if (start > body || static_cast<uint64_t>(bytes) > body - start) return false;
    e.data = s + start;
    e.bytes = static_cast<size_t>(bytes);
    e.storage = storage;
    pos = start + e.bytes;
    entries_[std::move(name)] = std::move(e);
  }
  if (pos != body) {
    entries_.clear();
    return false;
  }
  key_ = std::move(key);
  return true;
}

bool Blob::deserialize(const std::string& bytes) {
  char* p = nullptr;
  auto storage = aligned_buffer(bytes.data(), bytes.size(), &p);
  return parse(p, bytes.size(), storage);
}

namespace {

// Reads the file's `size` bytes into a fresh buffer, the checksum taken chunk by chunk while each
// is in cache. kCorrupt if the file shrank since fstat (a short read), kUnreadable with errno set.
BlobLoad read_whole(int fd, size_t size, std::shared_ptr<const void>* storage, bool* sum_ok) {
  char* buf = nullptr;
  *storage = aligned_buffer(nullptr, size, &buf);
  constexpr size_t kChunk = size_t(1) << 20;
  const size_t body = size - 8;
  ContentHash sum;
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd, buf + done, std::min(kChunk, size - done), static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return BlobLoad::kUnreadable;
    if (n == 0) return BlobLoad::kCorrupt;  // the file shrank since fstat
    if (done < body) sum.add(buf + done, std::min(static_cast<size_t>(n), body - done));
    done += static_cast<size_t>(n);
  }
  uint64_t stored;
  std::memcpy(&stored, buf + body, 8);
  *sum_ok = sum.value() == stored;
  return BlobLoad::kOk;
}

// Files from this size on are mapped (guarded: core/guarded_mapping.hpp), smaller ones read: a read
// of a small file costs less than setting up a mapping, and leaves no mapping to guard.
constexpr size_t kMapFrom = size_t(1) << 20;

}  // namespace

BlobLoad Blob::load_file(const std::string& path, std::string* why) {
  entries_.clear();
  key_.clear();
  auto fail = [&](BlobLoad status, int err) {
    if (why) *why = std::strerror(err);
    return status;
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail(errno == ENOENT ? BlobLoad::kMissing : BlobLoad::kUnreadable, errno);
  struct stat st;
  const bool stat_ok = ::fstat(fd, &st) == 0;
  if (!stat_ok || !S_ISREG(st.st_mode)) {
    const int err = !stat_ok ? errno : S_ISDIR(st.st_mode) ? EISDIR : EINVAL;
    ::close(fd);
    return fail(BlobLoad::kUnreadable, err);
  }
  const size_t size = static_cast<size_t>(st.st_size);
  if (size < 32) {
    ::close(fd);
    if (why) *why = "too short";
    return BlobLoad::kCorrupt;
  }
  int slot = -1;
  std::shared_ptr<const void> storage = size >= kMapFrom ? map_guarded(fd, size, path, &slot) : nullptr;
  bool verified = false;
  if (!storage) {
    const BlobLoad read = read_whole(fd, size, &storage, &verified);
    const int err = errno;
    if (read != BlobLoad::kOk) {
      ::close(fd);
      if (read == BlobLoad::kUnreadable) return fail(read, err);
      if (why) *why = "the file shrank while it was read";
      return read;
    }
    if (!verified) {
      ::close(fd);
      if (why) *why = "checksum or layout mismatch";
      return BlobLoad::kCorrupt;
    }
  }
  ::close(fd);  // a mapping keeps the file
  const char* bytes = static_cast<const char*>(storage.get());
  if (std::memcmp(bytes, kMagic, 7) == 0 && bytes[7] != kMagic[7]) {
    if (why) *why = std::string("blob format ") + bytes[7] + "; this deform reads format " + kMagic[7];
    return BlobLoad::kOtherFormat;
  }
  const bool ok = parse(bytes, size, storage, verified);
  // A mapped file that shrank during the checksum or the parse read zeros there: refused, and the
  // loss dismissed (nothing else read the mapping).
  if (slot >= 0 && guarded_mapping_lost(slot)) {
    dismiss_guarded_mapping(slot);
    entries_.clear();
    if (why) *why = "the file shrank while it was read";
    return BlobLoad::kCorrupt;
  }
  if (!ok) {
    if (why) *why = "checksum or layout mismatch";
    return BlobLoad::kCorrupt;
  }
  return BlobLoad::kOk;
}

}  // namespace deform
