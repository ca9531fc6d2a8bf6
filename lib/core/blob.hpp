#pragma once
// A checksummed binary container of named dense matrices: the stage-cache file format.
// Layout ("DFMBLOB3"): magic, the key record (byte count, text), entry count, entries (name, scalar
// type, rows, cols, byte count, zero padding to a 64-byte file offset, data), then a 64-bit checksum
// of everything before it. A truncated or corrupt file fails the checksum and is rejected.
//
// Format versions: 2 had no key record (an entry was trusted by its file name alone); 3 adds it, so
// that the stage cache can tell an entry of another key copied over this one's file (a sync tool, a
// hand-copied cache folder, a 64-bit collision) from its own. A file of another version loads as
// kOtherFormat, never misread.
//
// A blob loaded from a file maps it (read-only, shared with the page cache; from 1 MB on, smaller
// files are read) and its entries are views into the mapping: a farm task reading a 150 MB
// coordinate matrix copies nothing. The mapping is guarded (core/guarded_mapping.hpp): a file
// truncated in place under a running task cannot crash it with SIGBUS; its pages read as zeros and
// every later atomic write fails naming the file. The checksum pass over the mapping stays (it also
// faults the pages in, which the first frame would pay anyway). Copies of a Blob share its storage;
// views stay valid while any copy lives.
#include <Eigen/Core>
#include <complex>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

namespace deform {

/// Scalar type codes of blob entries, and the matrix types they hold.
template <typename M> struct BlobType;
template <> struct BlobType<Eigen::MatrixXd> { static constexpr char code = 'd'; };
template <> struct BlobType<Eigen::MatrixXf> { static constexpr char code = 'f'; };
template <> struct BlobType<Eigen::MatrixXi> { static constexpr char code = 'i'; };
template <> struct BlobType<Eigen::MatrixXcd> { static constexpr char code = 'c'; };
template <> struct BlobType<Eigen::MatrixXcf> { static constexpr char code = 'z'; };

/// How reading a blob file went.
enum class BlobLoad { kOk, kMissing, kUnreadable, kCorrupt, kOtherFormat };

class Blob {
 public:
  void put(const std::string& name, const Eigen::MatrixXd& m) { put_matrix(name, m); }
  void put(const std::string& name, const Eigen::MatrixXf& m) { put_matrix(name, m); }
  void put(const std::string& name, const Eigen::MatrixXi& m) { put_matrix(name, m); }
  void put(const std::string& name, const Eigen::MatrixXcd& m) { put_matrix(name, m); }
  void put(const std::string& name, const Eigen::MatrixXcf& m) { put_matrix(name, m); }
  void put(const std::string& name, const std::string& text);
  /// Take `m` over without copying it (a computed coordinate matrix can be most of memory): the
  /// entry's storage is the matrix itself.
  void put(const std::string& name, Eigen::MatrixXd&& m) { adopt_matrix(name, std::move(m)); }
  void put(const std::string& name, Eigen::MatrixXf&& m) { adopt_matrix(name, std::move(m)); }
  void put(const std::string& name, Eigen::MatrixXi&& m) { adopt_matrix(name, std::move(m)); }
  void put(const std::string& name, Eigen::MatrixXcd&& m) { adopt_matrix(name, std::move(m)); }
  void put(const std::string& name, Eigen::MatrixXcf&& m) { adopt_matrix(name, std::move(m)); }

  bool has(const std::string& name) const { return entries_.count(name) > 0; }

  /// The key record: text that says what the blob was computed from (the stage cache stores its full
  /// key here: core/blob.hpp layout), covered by the checksum. Empty by default.
  void set_key(std::string record) { key_ = std::move(record); }
  const std::string& key() const { return key_; }

  /// A read-only view of entry `name` (no copy); valid while this blob or a copy of it lives.
  /// @tparam M  Eigen::MatrixXd, MatrixXf, MatrixXi, MatrixXcd or MatrixXcf
  /// @throws RuntimeFailure if the entry is missing or holds another scalar type
  template <typename M>
  Eigen::Map<const M> view(const std::string& name) const {
    const Entry& e = find(name, BlobType<M>::code);
    return Eigen::Map<const M>(reinterpret_cast<const typename M::Scalar*>(e.data), e.rows, e.cols);
  }
  /// Copies of entries. @throws RuntimeFailure if the entry is missing or holds another scalar type
  Eigen::MatrixXd get_d(const std::string& name) const { return view<Eigen::MatrixXd>(name); }
  Eigen::MatrixXf get_f(const std::string& name) const { return view<Eigen::MatrixXf>(name); }
  Eigen::MatrixXi get_i(const std::string& name) const { return view<Eigen::MatrixXi>(name); }
  Eigen::MatrixXcd get_cd(const std::string& name) const { return view<Eigen::MatrixXcd>(name); }
  Eigen::MatrixXcf get_cf(const std::string& name) const { return view<Eigen::MatrixXcf>(name); }
  std::string get_text(const std::string& name) const;

  /// Why entry `name` does not fit what a reader expects, or "" if it does: present, of type M,
  /// `rows` by `cols` (-1: any), every value finite (floating types).
  template <typename M>
  std::string mismatch(const std::string& name, int64_t rows, int64_t cols) const {
    return mismatch_of(name, BlobType<M>::code, rows, cols);
  }
  /// The rows of an entry (-1 if absent), to check one entry's size against another's.
  int64_t rows(const std::string& name) const;

  std::string serialize() const;
  /// Write the bytes serialize() returns to `path`, streamed entry by entry (no second copy of the
  /// entries in memory). @throws RuntimeFailure naming the file if it cannot be written
  void write_file(const std::string& path) const;
  /// @return false (and leaves the blob empty) if the bytes are not a complete, intact blob
  bool deserialize(const std::string& bytes);
  /// Read the file and check it: kMissing if there is no such file, kUnreadable if it cannot be
  /// opened or read (permissions, a directory; `why` says what), kOtherFormat if it is a blob of
  /// another format version (an older deform's), kCorrupt if it is not a complete, intact blob (or
  /// shrank while being read). The blob is left empty unless kOk. A file truncated in place after
  /// the load cannot fault the views: see core/guarded_mapping.hpp.
  BlobLoad load_file(const std::string& path, std::string* why = nullptr);

 private:
  struct Entry {
    char type = 0;  // 'd' double, 'f' float, 'i' int32, 'c' complex<double>, 'z' complex<float>, 't' text
    int64_t rows = 0, cols = 0;
    const char* data = nullptr;  // into storage
    size_t bytes = 0;
    std::shared_ptr<const void> storage;  // the mapping or the buffer `data` points into
  };
  std::map<std::string, Entry> entries_;
  std::string key_;
  const Entry& find(const std::string& name, char type) const;
  std::string mismatch_of(const std::string& name, char type, int64_t rows, int64_t cols) const;
  void put_bytes(const std::string& name, char type, int64_t rows, int64_t cols, const void* data, size_t bytes);
  template <typename M>
  void put_matrix(const std::string& name, const M& m) {
    put_bytes(name, BlobType<M>::code, m.rows(), m.cols(), m.data(), sizeof(typename M::Scalar) * m.size());
  }
  template <typename M>
  void adopt_matrix(const std::string& name, M m) {
    auto owned = std::make_shared<const M>(std::move(m));
    Entry e;
    e.type = BlobType<M>::code;
    e.rows = owned->rows();
    e.cols = owned->cols();
    e.bytes = sizeof(typename M::Scalar) * static_cast<size_t>(owned->size());
    e.data = reinterpret_cast<const char*>(owned->data());
    e.storage = std::move(owned);
    entries_[name] = std::move(e);
  }
  /// The file layout, fed piece by piece to `sink(const void*, size_t)` (serialize, write_file).
  template <typename Sink>
  void emit(Sink& sink) const;
  /// @param verified  the checksum was computed while reading (load_file): not again
  bool parse(const char* p, size_t size, const std::shared_ptr<const void>& storage, bool verified = false);
};

}  // namespace deform
