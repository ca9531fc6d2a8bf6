#include "planar/map_points.hpp"

#include <algorithm>

#include "core/parallel.hpp"

namespace deform {
namespace {

// Rows per block: each column contributes one contiguous 64 KB run (double) per block, long enough
// for the prefetchers; the two accumulators (2 x 64 KB) stay in L2 (docs/PERFORMANCE_HISTORY.md,
// "map_points block size").
constexpr long kRows = 4096;

/// g[r] = sum_j K(r, j) c_j for rows [r0, r0 + len) of a column-major complex matrix, as real
/// arithmetic on the interleaved (re, im) storage: A1 = sum_j K_j Re(c_j), A2 = sum_j K_j Im(c_j)
/// elementwise, then g = (A1.re - A2.im, A1.im + A2.re). No shuffles in the inner loop: a plain
/// streaming multiply-add over contiguous memory. Columns are
/// taken four at a time, in index order, so each row's sum has a fixed order (bitwise the same for
/// any blocking and thread count; no FMA, so the SIMD and scalar paths round alike).
template <class T>
inline __attribute__((always_inline)) void gemv_block(const T* K, long m, long n, const T* c, long r0, long len,
                                                      T* g) {
  // 32-byte SIMD vectors (GCC/Clang vector extension): ymm in the AVX2 clone, xmm pairs otherwise
  typedef T vec __attribute__((vector_size(32)));
  constexpr long W = 32 / sizeof(T);
  alignas(64) T A1[2 * kRows], A2[2 * kRows];
  const long L = 2 * len, LV = L / W * W;  // the vector part; a short last block ends in scalars
  for (long t = 0; t < L; ++t) A1[t] = A2[t] = 0;
  long j = 0;
  for (; j + 4 <= n; j += 4) {
    const T* k0 = K + 2 * (j * m + r0);
    const T* k1 = k0 + 2 * m;
    const T* k2 = k1 + 2 * m;
    const T* k3 = k2 + 2 * m;
    const T a0 = c[2 * j], b0 = c[2 * j + 1], a1 = c[2 * j + 2], b1 = c[2 * j + 3];
    const T a2 = c[2 * j + 4], b2 = c[2 * j + 5], a3 = c[2 * j + 6], b3 = c[2 * j + 7];
    long t = 0;
    for (; t < LV; t += W) {
      vec x0, x1, x2, x3, s1, s2;
      __builtin_memcpy(&x0, k0 + t, sizeof x0);
      __builtin_memcpy(&x1, k1 + t, sizeof x1);
      __builtin_memcpy(&x2, k2 + t, sizeof x2);
      __builtin_memcpy(&x3, k3 + t, sizeof x3);
      __builtin_memcpy(&s1, A1 + t, sizeof s1);
      __builtin_memcpy(&s2, A2 + t, sizeof s2);
      s1 += (x0 * a0 + x1 * a1) + (x2 * a2 + x3 * a3);
      s2 += (x0 * b0 + x1 * b1) + (x2 * b2 + x3 * b3);
      __builtin_memcpy(A1 + t, &s1, sizeof s1);
      __builtin_memcpy(A2 + t, &s2, sizeof s2);
    }
    for (; t < L; ++t) {
      A1[t] += ((k0[t] * a0 + k1[t] * a1) + (k2[t] * a2 + k3[t] * a3));
      A2[t] += ((k0[t] * b0 + k1[t] * b1) + (k2[t] * b2 + k3[t] * b3));
    }
  }
  for (; j < n; ++j) {
    const T* k0 = K + 2 * (j * m + r0);
    const T a0 = c[2 * j], b0 = c[2 * j + 1];
    long t = 0;
    for (; t < LV; t += W) {
      vec x0, s1, s2;
      __builtin_memcpy(&x0, k0 + t, sizeof x0);
      __builtin_memcpy(&s1, A1 + t, sizeof s1);
      __builtin_memcpy(&s2, A2 + t, sizeof s2);
      s1 += x0 * a0;
      s2 += x0 * b0;
      __builtin_memcpy(A1 + t, &s1, sizeof s1);
      __builtin_memcpy(A2 + t, &s2, sizeof s2);
    }
    for (; t < L; ++t) {
      A1[t] += k0[t] * a0;
      A2[t] += k0[t] * b0;
    }
  }
  for (long r = 0; r < len; ++r) {
    g[2 * (r0 + r)] = A1[2 * r] - A2[2 * r + 1];
    g[2 * (r0 + r) + 1] = A1[2 * r + 1] + A2[2 * r];
  }
}

template <class T>
void gemv_default(const T* K, long m, long n, const T* c, long r0, long len, T* g) {
  gemv_block(K, m, n, c, r0, len, g);
}

// AVX2 clone, picked at run time: 4 doubles / 8 floats per instruction (the project builds for
// baseline x86-64, SSE2). Without FMA on purpose, see gemv_block.
template <class T>
__attribute__((target("avx2"))) void gemv_avx2(const T* K, long m, long n, const T* c, long r0, long len, T* g) {
  gemv_block(K, m, n, c, r0, len, g);
}

template <class T, class Mat, class Vec>
Vec map_rows(const Mat& K, const Vec& c) {
  const long m = K.rows(), n = K.cols();
  Vec g(m);
  const T* k = reinterpret_cast<const T*>(K.data());
  const T* cc = reinterpret_cast<const T*>(c.data());
  T* gg = reinterpret_cast<T*>(g.data());
  auto kernel = __builtin_cpu_supports("avx2") ? &gemv_avx2<T> : &gemv_default<T>;
  // fixed blocks whatever the thread count
  const long blocks = (m + kRows - 1) / kRows;
  parallel_for(blocks, 2, [&](long b, long e) {
    for (long i = b; i < e; ++i) kernel(k, m, n, cc, i * kRows, std::min(kRows, m - i * kRows), gg);
  });
  return g;
}

}  // namespace

Eigen::VectorXcd map_points(const Eigen::MatrixXcd& K, const Eigen::VectorXcd& c) {
  return map_rows<double>(K, c);
}
Eigen::VectorXcf map_points(const Eigen::MatrixXcf& K, const Eigen::VectorXcf& c) {
  return map_rows<float>(K, c);
}
Eigen::VectorXcd map_points(const Eigen::Map<const Eigen::MatrixXcd>& K, const Eigen::VectorXcd& c) {
  return map_rows<double>(K, c);
}
Eigen::VectorXcf map_points(const Eigen::Map<const Eigen::MatrixXcf>& K, const Eigen::VectorXcf& c) {
  return map_rows<float>(K, c);
}

}  // namespace deform
