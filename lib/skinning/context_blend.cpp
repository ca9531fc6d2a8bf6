// Compiled with -ffp-contract=off (skinning/module.cmake): the AVX2 build must not fuse a multiply
// and an add that the portable build rounds twice.
#include "skinning/context_blend.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "skinning/example_encoding.hpp"

namespace deform {
namespace {

/// Doubles in a SIMD register, one face per lane (GCC/Clang vector extensions): 4 in an AVX2 ymm
/// register, 2 in an SSE2 xmm register. The portable build runs a block as two halves of 2 lanes
/// (a 4-double vector without AVX is lowered through the stack); lane by lane the operations are
/// the same IEEE ones either way.
typedef double Lanes4 __attribute__((vector_size(32)));
typedef double Lanes2 __attribute__((vector_size(16)));

#define DEFORM_KERNEL_INLINE inline __attribute__((always_inline))

template <typename V>
constexpr int kWidth = sizeof(V) / sizeof(double);
static_assert(kContextLanes % kWidth<Lanes4> == 0 && kContextLanes % kWidth<Lanes2> == 0, "whole registers per block");

template <typename V>
DEFORM_KERNEL_INLINE V load_lanes(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);  // unaligned load
  return v;
}

/// out = r B for a row r and a 3x3 B, summed left to right as rotation_times_decoded does.
template <typename V>
DEFORM_KERNEL_INLINE void row_times(const V (&r)[3], const V (&B)[3][3], V (&out)[3]) {
  for (int j = 0; j < 3; ++j) out[j] = r[0] * B[0][j] + r[1] * B[1][j] + r[2] * B[2][j];
}

/// The kernel's one source, inlined into both builds. Per group of W faces (a block or half of
/// one): the weights of each lane's face (W examples at once, one sum per example), the blend in
/// face lanes, the decode of exp(log Q) as in rotation_times_decoded, then R exp(log Q) applied to
/// the blended S g_c.
template <typename V>
DEFORM_KERNEL_INLINE void blend_blocks(const ContextFaceFields& fields, const SparseWeights& u,
                                       const ContextAnchorWeights& aw, const Eigen::Matrix3d* R, double* terms,
                                       long block_begin, long block_end) {
  constexpr int L = kContextLanes, W = kWidth<V>;
  const int D = fields.examples, P = aw.padded;
  const long nf = fields.faces;
  const int chunks = P / W;
  const double* fv = fields.values.data();
  const double* gv = fields.rest.data();
  const double* wv = aw.values.data();
  for (long b = block_begin; b < block_end; ++b)
    for (int lb = 0; lb < L; lb += W) {
      const long m0 = b * L + lb;  // this group's first face; its lanes sit at offset lb in the block
      if (m0 >= nf) break;
      const int n = static_cast<int>(std::min<long>(W, nf - m0));
      const bool full = n == W;  // every group but maybe the last ones
      // d = [log Q | S g_0 | S g_1] of the rest pose: [0 | g_0 | g_1].
      V d[kEncodedColumns];
#pragma GCC unroll 3
      for (int s = 0; s < 3; ++s) d[s] = V{};
#pragma GCC unroll 6
      for (int s = 3; s < kEncodedColumns; ++s) d[s] = load_lanes<V>(gv + (b * 6 + s - 3) * L + lb);
      for (int c = 0; c < chunks; ++c) {
        // w_j(m) = sum_i u_i(m) a_ij for examples cW..cW+W-1: one vector sum over the face's entries.
        double w[W][W];  // [example in chunk][lane]
#pragma GCC unroll 4
        for (int l = 0; l < W; ++l) {
          V acc = V{};
          if (full || l < n)
            for (int e = u.offset[m0 + l], e1 = u.offset[m0 + l + 1]; e < e1; ++e)
              acc += u.weight[e] * load_lanes<V>(wv + static_cast<long>(u.bone[e]) * P + c * W);
#pragma GCC unroll 4
          for (int k = 0; k < W; ++k) w[k][l] = acc[k];
        }
        const int jn = std::min(W, D - c * W);
        for (int k = 0; k < jn; ++k) {
          const V wk = load_lanes<V>(w[k]);
          const double* f = fv + ((b * D + c * W + k) * kEncodedColumns) * L + lb;
#pragma GCC unroll 9
          for (int s = 0; s < kEncodedColumns; ++s) d[s] = d[s] + wk * load_lanes<V>(f + s * L);
        }
      }
      // exp(log Q) by Rodrigues (rotation_times_decoded): the series in every lane, the closed form
      // for the rare lanes beyond its range.
      const V x = d[0], y = d[1], z = d[2];
      const V t2 = x * x + y * y + z * z;
      V a, bb;
      rodrigues_series(t2, a, bb);
      for (int l = 0; l < n; ++l)
        if (!(t2[l] < kRodriguesSeriesLimit)) {
          double al, bl;
          rodrigues_coefficients(t2[l], al, bl);
          a[l] = al;
          bb[l] = bl;
        }
      const V Q[3][3] = {{1.0 + bb * (x * x - t2), bb * x * y - a * z, bb * x * z + a * y},
                         {bb * x * y + a * z, 1.0 + bb * (y * y - t2), bb * y * z - a * x},
                         {bb * x * z - a * y, bb * y * z + a * x, 1.0 + bb * (z * z - t2)}};
      // Corner terms (R Q)(S g_c): c = 0, 1 from the blend; c = 2 by g_2 = -(g_0 + g_1).
#pragma GCC unroll 3
      for (int r = 0; r < 3; ++r) {
        V Rr[3];
#pragma GCC unroll 3
        for (int j = 0; j < 3; ++j) {
          V column = {};
#pragma GCC unroll 4
          for (int l = 0; l < W; ++l)
            if (full || l < n) column[l] = R[m0 + l](r, j);
          Rr[j] = column;
        }
        V RQr[3];
        row_times(Rr, Q, RQr);
        const V v0 = RQr[0] * d[3] + RQr[1] * d[4] + RQr[2] * d[5];
        const V v1 = RQr[0] * d[6] + RQr[1] * d[7] + RQr[2] * d[8];
        const V v2 = -(v0 + v1);
#pragma GCC unroll 4
        for (int l = 0; l < W; ++l)
          if (full || l < n) {
            double* t = terms + 9 * (m0 + l) + r;
            t[0] = v0[l];
            t[3] = v1[l];
            t[6] = v2[l];
          }
      }
    }
}

void blend_portable(const ContextFaceFields& fields, const SparseWeights& u, const ContextAnchorWeights& aw,
                    const Eigen::Matrix3d* R, double* terms, long block_begin, long block_end) {
  blend_blocks<Lanes2>(fields, u, aw, R, terms, block_begin, block_end);
}

__attribute__((target("avx2"))) void blend_avx2(const ContextFaceFields& fields, const SparseWeights& u,
                                                const ContextAnchorWeights& aw, const Eigen::Matrix3d* R,
                                                double* terms, long block_begin, long block_end) {
  blend_blocks<Lanes4>(fields, u, aw, R, terms, block_begin, block_end);
}

}  // namespace

ContextFaceFields context_face_fields(const Eigen::MatrixXd& fields, const std::vector<Eigen::Vector3d>& corner_gradients) {
  ContextFaceFields out;
  out.faces = static_cast<int>(fields.rows());
  out.examples = static_cast<int>(fields.cols() / kEncodedColumns);
  if (corner_gradients.size() != 3 * static_cast<size_t>(out.faces))
    throw std::logic_error("context_face_fields: " + std::to_string(corner_gradients.size()) + " corner gradients for " +
                           std::to_string(out.faces) + " faces");
  const long blocks = (out.faces + kContextLanes - 1) / kContextLanes;
  out.values.assign(static_cast<size_t>(blocks) * out.examples * kEncodedColumns * kContextLanes, 0.0);
  out.rest.assign(static_cast<size_t>(blocks) * 6 * kContextLanes, 0.0);
  for (long m = 0; m < out.faces; ++m) {
    const long b = m / kContextLanes, l = m % kContextLanes;
    const Eigen::Vector3d g[2] = {corner_gradients[3 * m], corner_gradients[3 * m + 1]};
    for (int s = 0; s < 6; ++s) out.rest[(b * 6 + s) * kContextLanes + l] = g[s / 3](s % 3);
    for (int j = 0; j < out.examples; ++j) {
      const auto v = fields.row(m).segment<kEncodedColumns>(kEncodedColumns * j);
      Eigen::Matrix3d S;  // S_j - I: the fields are less the identity
      S << v(3), v(6), v(7), v(6), v(4), v(8), v(7), v(8), v(5);
      const Eigen::Vector3d sg[2] = {S * g[0], S * g[1]};
      double* o = out.values.data() + ((b * out.examples + j) * kEncodedColumns) * kContextLanes + l;
      for (int s = 0; s < 3; ++s) o[s * kContextLanes] = v(s);
      for (int s = 3; s < kEncodedColumns; ++s) o[s * kContextLanes] = sg[(s - 3) / 3]((s - 3) % 3);
    }
  }
  return out;
}

void context_anchor_weights(const Eigen::MatrixXd& a, ContextAnchorWeights& out) {
  const int D = static_cast<int>(a.cols()) - 1;
  out.padded = (D + kContextLanes - 1) / kContextLanes * kContextLanes;
  out.values.assign(static_cast<size_t>(a.rows()) * out.padded, 0.0);  // keeps the capacity
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (int j = 0; j < D; ++j) out.values[static_cast<size_t>(i) * out.padded + j] = a(i, j + 1);
}

bool context_kernel_avx2_supported() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}

void blend_context_faces(const ContextFaceFields& fields, const SparseWeights& bases,
                         const ContextAnchorWeights& weights, const std::vector<Eigen::Matrix3d>& R,
                         Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms, long block_begin,
                         long block_end, ContextKernel kernel) {
  if (kernel == ContextKernel::kAuto)
    kernel = context_kernel_avx2_supported() ? ContextKernel::kAvx2 : ContextKernel::kPortable;
  if (kernel == ContextKernel::kAvx2 && !context_kernel_avx2_supported())
    throw std::logic_error("blend_context_faces: the AVX2 build was asked for on a CPU without AVX2");
  if (kernel == ContextKernel::kAvx2)
    blend_avx2(fields, bases, weights, R.data(), terms.data(), block_begin, block_end);
  else
    blend_portable(fields, bases, weights, R.data(), terms.data(), block_begin, block_end);
}

}  // namespace deform
