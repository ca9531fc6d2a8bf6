#include "mesh/obj_texcoords.hpp"

#include <cstdlib>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace deform {

Eigen::MatrixXd read_obj_texcoords(const std::string& path) {
  const std::string text = read_file_bytes(path);
  std::vector<double> uv;
  size_t at = 0;
  long line = 1;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();
    if (end - at > 3 && text.compare(at, 3, "vt ") == 0) {
      const std::string rec = text.substr(at + 3, end - at - 3);
      const char* p = rec.c_str();
      char* q = nullptr;
      for (int k = 0; k < 2; ++k, p = q) {
        const double d = std::strtod(p, &q);
        if (q == p) throw InputError(path, "line " + std::to_string(line) + ": a vt record without two numbers");
        uv.push_back(d);
      }
    }
    at = end + 1;
    ++line;
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(uv.size() / 2), 2);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) << uv[2 * i], uv[2 * i + 1];
  return out;
}

}  // namespace deform
