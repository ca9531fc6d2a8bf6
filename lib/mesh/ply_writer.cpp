#include "mesh/ply_writer.hpp"

#include <cstdint>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace deform {

namespace {

bool valid_name(const std::string& s) {
  if (s.empty() || s == "x" || s == "y" || s == "z" || s == "red" || s == "green" || s == "blue") return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

void check_inputs(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                  const Eigen::Matrix<unsigned char, Eigen::Dynamic, 3>& colours, const std::vector<PlyScalar>& scalars,
                  const std::vector<std::string>& comments) {
  const std::string w = "cannot write " + path + ": ";
  if (V.rows() > 0 && V.cols() != 3) throw RuntimeFailure(w + "vertices must be #V by 3");
  if (F.rows() > 0 && F.cols() != 3) throw RuntimeFailure(w + "faces must be #F by 3");
  if (colours.rows() != V.rows())
    throw RuntimeFailure(w + std::to_string(colours.rows()) + " colours for " + std::to_string(V.rows()) + " vertices");
  if (!V.allFinite()) throw RuntimeFailure(w + "a vertex is not finite");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()))
    throw RuntimeFailure(w + "a face index is out of range");
  for (const PlyScalar& s : scalars) {
    if (!valid_name(s.name)) throw RuntimeFailure(w + "bad property name '" + s.name + "'");
    if (s.values.size() != V.rows())
      throw RuntimeFailure(w + "property " + s.name + " has " + std::to_string(s.values.size()) + " values for " +
                           std::to_string(V.rows()) + " vertices");
  }
  for (const std::string& c : comments)
    if (c.find('\n') != std::string::npos || c.find('\r') != std::string::npos)
      throw RuntimeFailure(w + "a comment holds a line break");
}

/// Appends the n bytes at src in little-endian order.
void put_le(std::string& out, const void* src, size_t n) {
  const uint16_t probe = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  const char* s = static_cast<const char*>(src);
  for (size_t i = 0; i < n; ++i) out.push_back(little ? s[i] : s[n - 1 - i]);
}

}  // namespace

void write_coloured_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                        const Eigen::Matrix<unsigned char, Eigen::Dynamic, 3>& colours,
                        const std::vector<PlyScalar>& scalars, const std::vector<std::string>& comments) {
  check_inputs(path, V, F, colours, scalars, comments);
  std::string out = "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& c : comments) out += "comment " + c + "\n";
  out += "element vertex " + std::to_string(V.rows()) +
         "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\n";
  for (const PlyScalar& s : scalars) out += "property float " + s.name + "\n";
  out += "element face " + std::to_string(F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + static_cast<size_t>(V.rows()) * (27 + 4 * scalars.size()) +
              static_cast<size_t>(F.rows()) * 13);
  static_assert(sizeof(double) == 8 && sizeof(float) == 4 && sizeof(int32_t) == 4, "PLY sizes");
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = V(i, k) == 0 ? 0.0 : V(i, k);  // no -0: the same bytes for the same mesh
      put_le(out, &v, 8);
    }
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<char>(colours(i, k)));
    for (const PlyScalar& s : scalars) {
      const float f = static_cast<float>(s.values[i]);
      put_le(out, &f, 4);
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    out.push_back(3);
    for (int k = 0; k < 3; ++k) {
      const int32_t idx = F(f, k);
      put_le(out, &idx, 4);
    }
  }
  write_text_atomic(path, out);
}

}  // namespace deform
