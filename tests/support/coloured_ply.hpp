#pragma once
// A test-side reader of binary little-endian PLY vertex properties (double, float, uchar, int), by
// name: the oracle of write_coloured_ply's colours and scalar properties, written apart from deform's
// own PLY reader (which skips them).
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace deform_test {

struct PlyVertices {
  long count = 0;
  std::vector<std::string> comments;
  std::map<std::string, std::vector<double>> props;  ///< name -> #V values
};

inline PlyVertices read_ply_vertices(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string bytes = ss.str();
  const size_t end = bytes.find("end_header\n");
  if (end == std::string::npos) throw std::runtime_error(path + ": no end_header");
  std::istringstream head(bytes.substr(0, end));
  PlyVertices out;
  std::vector<std::pair<std::string, std::string>> props;  // type, name of the vertex element
  std::string line, element;
  while (std::getline(head, line)) {
    std::istringstream l(line);
    std::string w;
    l >> w;
    if (w == "format" && line != "format binary_little_endian 1.0") throw std::runtime_error(path + ": " + line);
    if (w == "comment") out.comments.push_back(line.substr(8));
    if (w == "element") {
      l >> element;
      if (element == "vertex") l >> out.count;
    }
    if (w == "property" && element == "vertex") {
      std::string type, name;
      l >> type >> name;
      props.push_back({type, name});
    }
  }
  size_t p = end + 11;
  for (long v = 0; v < out.count; ++v)
    for (const auto& [type, name] : props) {
      double value = 0;
      if (type == "double") {
        std::memcpy(&value, bytes.data() + p, 8);
        p += 8;
      } else if (type == "float") {
        float x;
        std::memcpy(&x, bytes.data() + p, 4);
        value = x;
        p += 4;
      } else if (type == "uchar") {
        value = static_cast<unsigned char>(bytes[p]);
        p += 1;
      } else if (type == "int") {
        int32_t x;
        std::memcpy(&x, bytes.data() + p, 4);
        value = x;
        p += 4;
      } else {
        throw std::runtime_error(path + ": property type " + type);
      }
      if (p > bytes.size()) throw std::runtime_error(path + ": truncated");
      out.props[name].push_back(value);
    }
  return out;
}

}  // namespace deform_test
