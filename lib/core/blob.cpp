#include "core/blob.hpp"

#include <cstring>

#include "core/content_hash.hpp"
#include "core/error.hpp"

namespace deform {
namespace {
constexpr char kMagic[8] = {'D', 'F', 'M', 'B', 'L', 'O', 'B', '1'};

template <typename M>
std::vector<char> bytes_of(const M& m) {
  std::vector<char> out(sizeof(typename M::Scalar) * m.size());
  if (!out.empty()) std::memcpy(out.data(), m.data(), out.size());
  return out;
}
template <typename M>
M matrix_of(const std::vector<char>& d, int64_t rows, int64_t cols) {
  M m(rows, cols);
  if (!d.empty()) std::memcpy(m.data(), d.data(), d.size());
  return m;
}
void append(std::string& s, const void* p, size_t n) { s.append(static_cast<const char*>(p), n); }
}  // namespace

#define DEFORM_BLOB_PUT(T, code)                                  \
  void Blob::put(const std::string& name, const T& m) {           \
    entries_[name] = Entry{code, m.rows(), m.cols(), bytes_of(m)}; \
  }
DEFORM_BLOB_PUT(Eigen::MatrixXd, 'd')
DEFORM_BLOB_PUT(Eigen::MatrixXf, 'f')
DEFORM_BLOB_PUT(Eigen::MatrixXi, 'i')
DEFORM_BLOB_PUT(Eigen::MatrixXcd, 'c')
DEFORM_BLOB_PUT(Eigen::MatrixXcf, 'z')
#undef DEFORM_BLOB_PUT

void Blob::put(const std::string& name, const std::string& text) {
  entries_[name] = Entry{'t', static_cast<int64_t>(text.size()), 1, std::vector<char>(text.begin(), text.end())};
}

const Blob::Entry& Blob::find(const std::string& name, char type) const {
  auto it = entries_.find(name);
  if (it == entries_.end() || it->second.type != type)
    throw RuntimeFailure("cache entry '" + name + "' is missing or has the wrong type");
  return it->second;
}

Eigen::MatrixXd Blob::get_d(const std::string& n) const {
  const Entry& e = find(n, 'd');
  return matrix_of<Eigen::MatrixXd>(e.data, e.rows, e.cols);
}
Eigen::MatrixXf Blob::get_f(const std::string& n) const {
  const Entry& e = find(n, 'f');
  return matrix_of<Eigen::MatrixXf>(e.data, e.rows, e.cols);
}
Eigen::MatrixXi Blob::get_i(const std::string& n) const {
  const Entry& e = find(n, 'i');
  return matrix_of<Eigen::MatrixXi>(e.data, e.rows, e.cols);
}
Eigen::MatrixXcd Blob::get_cd(const std::string& n) const {
  const Entry& e = find(n, 'c');
  return matrix_of<Eigen::MatrixXcd>(e.data, e.rows, e.cols);
}
Eigen::MatrixXcf Blob::get_cf(const std::string& n) const {
  const Entry& e = find(n, 'z');
  return matrix_of<Eigen::MatrixXcf>(e.data, e.rows, e.cols);
}
std::string Blob::get_text(const std::string& n) const {
  const Entry& e = find(n, 't');
  return std::string(e.data.begin(), e.data.end());
}

std::string Blob::serialize() const {
  std::string s;
  append(s, kMagic, 8);
  const int64_t count = static_cast<int64_t>(entries_.size());
  append(s, &count, 8);
  for (const auto& [name, e] : entries_) {
    const int64_t len = static_cast<int64_t>(name.size());
    append(s, &len, 8);
    s += name;
    s.push_back(e.type);
    append(s, &e.rows, 8);
    append(s, &e.cols, 8);
    const int64_t bytes = static_cast<int64_t>(e.data.size());
    append(s, &bytes, 8);
    append(s, e.data.data(), e.data.size());
  }
  const uint64_t sum = hash_bytes(s.data(), s.size());
  append(s, &sum, 8);
  return s;
}

bool Blob::deserialize(const std::string& s) {
  entries_.clear();
  if (s.size() < 24 || std::memcmp(s.data(), kMagic, 8) != 0) return false;
  uint64_t sum;
  std::memcpy(&sum, s.data() + s.size() - 8, 8);
  const size_t body = s.size() - 8;
  if (hash_bytes(s.data(), body) != sum) return false;
  size_t pos = 8;
  auto read = [&](void* out, size_t n) {
    if (pos + n > body) return false;
    std::memcpy(out, s.data() + pos, n);
    pos += n;
    return true;
  };
  int64_t count;
  if (!read(&count, 8) || count < 0) return false;
  for (int64_t i = 0; i < count; ++i) {
    int64_t len;
    if (!read(&len, 8) || len < 0 || pos + static_cast<size_t>(len) > body) return false;
    std::string name = s.substr(pos, static_cast<size_t>(len));
    pos += static_cast<size_t>(len);
    Entry e;
    int64_t bytes;
    if (!read(&e.type, 1) || !read(&e.rows, 8) || !read(&e.cols, 8) || !read(&bytes, 8)) return false;
    if (bytes < 0 || pos + static_cast<size_t>(bytes) > body) return false;
    e.data.assign(s.data() + pos, s.data() + pos + bytes);
    pos += static_cast<size_t>(bytes);
    entries_[name] = std::move(e);
  }
  if (pos != body) {
    entries_.clear();
    return false;
  }
  return true;
}

}  // namespace deform
