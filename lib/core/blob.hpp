#pragma once
// A checksummed binary container of named dense matrices: the stage-cache file format.
// Layout: "DFMBLOB1", entry count, entries (name, scalar type, rows, cols, data), then a 64-bit
// checksum of everything before it. A truncated or corrupt file fails the checksum and is rejected.
#include <Eigen/Core>
#include <complex>
#include <map>
#include <string>
#include <vector>

namespace deform {

class Blob {
 public:
  void put(const std::string& name, const Eigen::MatrixXd& m);
  void put(const std::string& name, const Eigen::MatrixXf& m);
  void put(const std::string& name, const Eigen::MatrixXi& m);
  void put(const std::string& name, const Eigen::MatrixXcd& m);
  void put(const std::string& name, const Eigen::MatrixXcf& m);
  void put(const std::string& name, const std::string& text);

  bool has(const std::string& name) const { return entries_.count(name) > 0; }
  /// @throws RuntimeFailure if the entry is missing or holds another scalar type
  Eigen::MatrixXd get_d(const std::string& name) const;
  Eigen::MatrixXf get_f(const std::string& name) const;
  Eigen::MatrixXi get_i(const std::string& name) const;
  Eigen::MatrixXcd get_cd(const std::string& name) const;
  Eigen::MatrixXcf get_cf(const std::string& name) const;
  std::string get_text(const std::string& name) const;

  std::string serialize() const;
  /// @return false (and leaves the blob empty) if the bytes are not a complete, intact blob
  bool deserialize(const std::string& bytes);

 private:
  struct Entry {
    char type;  // 'd' double, 'f' float, 'i' int32, 'c' complex<double>, 'z' complex<float>, 't' text
    int64_t rows = 0, cols = 0;
    std::vector<char> data;
  };
  std::map<std::string, Entry> entries_;
  const Entry& find(const std::string& name, char type) const;
};

}  // namespace deform
