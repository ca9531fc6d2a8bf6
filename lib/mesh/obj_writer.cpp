#include "mesh/obj_writer.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace deform {

namespace {

void check_shapes(const char* what, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                  const Eigen::MatrixXd* UV, const Eigen::MatrixXd* N = nullptr) {
  const std::string w(what);
  if (V.rows() > 0 && V.cols() != 3)
    throw RuntimeFailure(w + ": vertices must be #V by 3, got " + std::to_string(V.cols()) + " columns");
  if (F.rows() > 0 && F.cols() != 3)
    throw RuntimeFailure(w + ": faces must be #F by 3, got " + std::to_string(F.cols()) + " columns");
  if (UV && (UV->rows() != V.rows() || UV->cols() != 2))
    throw RuntimeFailure(w + ": UV must be #V by 2, got " + std::to_string(UV->rows()) + " by " +
                         std::to_string(UV->cols()));
  if (N && (N->rows() != V.rows() || N->cols() != 3))
    throw RuntimeFailure(w + ": normals must be #V by 3, got " + std::to_string(N->rows()) + " by " +
                         std::to_string(N->cols()));
  if (N && !N->allFinite()) throw RuntimeFailure(w + ": normals hold NaN or inf");
  if (!V.allFinite()) {
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      if (!V.row(i).allFinite()) throw RuntimeFailure(w + ": vertex " + std::to_string(i) + " is not finite");
  }
  if (UV && !UV->allFinite()) throw RuntimeFailure(w + ": UV holds NaN or inf");
  const long nv = V.rows();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (F(f, k) < 0 || F(f, k) >= nv)
        throw RuntimeFailure(w + ": face " + std::to_string(f) + " refers to vertex " +
                             std::to_string(F(f, k)) + " of " + std::to_string(nv));
}

inline char* put_double(char* p, double v) {
  if (v == 0) v = 0;  // -0 -> 0
  return std::to_chars(p, p + 32, v).ptr;
}

inline char* put_int(char* p, long v) { return std::to_chars(p, p + 24, v).ptr; }

}  // namespace

std::string format_obj(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd* UV,
                       const Eigen::MatrixXd* N) {
  check_shapes("format_obj", V, F, UV, N);
  // Upper bounds per line (24 chars per double, 11 per index) so the buffer is sized once and
  // written through a raw pointer: no reallocation, no per-number std::string.
  const size_t bound = static_cast<size_t>(V.rows()) * (3 + 3 * 25) +
                       (UV ? static_cast<size_t>(V.rows()) * (4 + 2 * 25) : 0) +
                       (N ? static_cast<size_t>(V.rows()) * (4 + 3 * 25) : 0) +
                       static_cast<size_t>(F.rows()) * (2 + 3 * (12 + (UV ? 12 : 0) + (N ? 13 : 0))) + 16;
  std::string out;
  out.resize(bound);
  char* p = out.data();
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    *p++ = 'v';
    for (int k = 0; k < 3; ++k) {
      *p++ = ' ';
      p = put_double(p, V(i, k));
    }
    *p++ = '\n';
  }
  if (UV) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      *p++ = 'v';
      *p++ = 't';
      for (int k = 0; k < 2; ++k) {
        *p++ = ' ';
        p = put_double(p, (*UV)(i, k));
      }
      *p++ = '\n';
    }
  }
  if (N) {
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      *p++ = 'v';
      *p++ = 'n';
      for (int k = 0; k < 3; ++k) {
        *p++ = ' ';
        p = put_double(p, (*N)(i, k));
      }
      *p++ = '\n';
    }
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    *p++ = 'f';
    for (int k = 0; k < 3; ++k) {
      *p++ = ' ';
      const long idx = F(f, k) + 1;
      p = put_int(p, idx);
      if (UV) {
        *p++ = '/';
        p = put_int(p, idx);
      }
      if (N) {  // per-vertex normals, indexed as the vertices: `a//a` or `a/a/a`
        if (!UV) *p++ = '/';
        *p++ = '/';
        p = put_int(p, idx);
      }
    }
    *p++ = '\n';
  }
  out.resize(static_cast<size_t>(p - out.data()));
  return out;
}

void write_obj(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
               const Eigen::MatrixXd* UV, const Eigen::MatrixXd* N) {
  write_text_atomic(path, format_obj(V, F, UV, N));
}

void write_ply(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  check_shapes("write_ply", V, F, nullptr);
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by deform\nelement vertex " +
                    std::to_string(V.rows()) +
                    "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                    std::to_string(F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const size_t head = out.size();
  out.resize(head + static_cast<size_t>(V.rows()) * 24 + static_cast<size_t>(F.rows()) * 13);
  char* p = out.data() + head;
  static_assert(sizeof(double) == 8 && sizeof(int32_t) == 4, "PLY sizes");
  const uint16_t probe = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  auto put = [&](const void* src, size_t n) {
    if (little) {
      std::memcpy(p, src, n);
    } else {
      for (size_t i = 0; i < n; ++i) p[i] = static_cast<const char*>(src)[n - 1 - i];
    }
    p += n;
  };
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      const double v = V(i, k) == 0 ? 0.0 : V(i, k);
      put(&v, 8);
    }
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    *p++ = 3;
    for (int k = 0; k < 3; ++k) {
      const int32_t idx = F(f, k);
      put(&idx, 4);
    }
  }
  write_text_atomic(path, out);
}

}  // namespace deform
