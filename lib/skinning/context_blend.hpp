#pragma once
// The per-face, per-frame kernel of the context method (thesis eq. 2.4 composed with R(f), fed to
// the stitch of eq. 2.3): spread the anchors' WPSD weights through the harmonic bases (section 2.5),
// blend each face's reconstructed example fields with them, decode exp(log Q), compose it with the
// skeletal rotation and apply the result to the face's area-weighted corner gradients, which is the
// divergence's per-corner term (PoissonStitcher::solve_corner_terms). The S part of each example is
// stored already applied to the corner gradients, (S_j - I) g_c: S enters eq. 2.4 linearly, so the
// blend commutes with that product, and a frame needs one 3x3 product fewer than R Q S followed by
// the divergence's (R Q S) g_c. The faces are processed in blocks of kContextLanes, one face per
// SIMD lane, with the fields laid out block by block (structure of arrays): the decode and the
// products are then pure lane-wise arithmetic.
//
// Two builds of the same source: a portable one (SSE2, any x86-64) and an AVX2 one chosen at run
// time. Both do the same IEEE operations in the same order lane by lane (no FMA, no reassociation;
// this file is compiled with -ffp-contract=off), so frames are byte-identical on every machine.
#include <Eigen/Core>
#include <vector>

#include "skinning/sparse_weights.hpp"

namespace deform {

/// Faces per block: one face per lane of a 4-double vector (one AVX2 register, two SSE2 ones).
constexpr int kContextLanes = 4;

/// Example fields of every face in the kernel's layout.
struct ContextFaceFields {
  int faces = 0;     ///< #F
  int examples = 0;  ///< D
  /// Block b (faces 4b..4b+3), example j, scalar s, lane l at ((b D + j) 9 + s) 4 + l, from the
  /// example's field less the identity (d'_j - id): s = 0..2 its log Q, s = 3..5 (S_j - I) g_0,
  /// s = 6..8 (S_j - I) g_1, with g_c the face's area-weighted corner gradient. Lanes past #F are 0.
  std::vector<double> values;
  /// Block b, scalar s, lane l at (6 b + s) 4 + l: g_0 (s = 0..2) and g_1 (s = 3..5), the rest pose's share.
  std::vector<double> rest;
};

/// Lay out example fields for blend_context_faces.
///
/// @param fields            #F by 9D: example j's fields less the identity in columns 9j..9j+8
///                          (EncodedExample layout)
/// @param corner_gradients  3#F area-weighted corner gradients (PoissonStitcher::corner_gradients)
/// @return                  the kernel's layout
/// @throws std::logic_error if the sizes do not match
ContextFaceFields context_face_fields(const Eigen::MatrixXd& fields, const std::vector<Eigen::Vector3d>& corner_gradients);

/// The anchors' weights as the kernel reads them.
struct ContextAnchorWeights {
  int padded = 0;              ///< row stride: D rounded up to a multiple of kContextLanes
  std::vector<double> values;  ///< #A by padded, example j's weight a_{i,j+1} at i padded + j, zeros after D
};

/// Fill `out` from WPSD weights (column 0, the rest pose, is left out: the weights sum to 1, so its
/// share is implicit). Reuses out's storage (no allocation once it is large enough).
///
/// @param a    #A by D+1 weights (wpsd_weights)
/// @param out  filled
void context_anchor_weights(const Eigen::MatrixXd& a, ContextAnchorWeights& out);

/// Which build of the kernel runs.
enum class ContextKernel { kAuto, kPortable, kAvx2 };

/// True if this CPU runs the AVX2 build.
bool context_kernel_avx2_supported();

/// Per face m in blocks [block_begin, block_end): the corner terms M g_c of M = R(m) exp(log Q) S,
/// d(m) = id + sum_j w_j(m) (d'_j(m) - id), w_j(m) = sum_i u_i(m) a_ij (the WPSD weights spread through
/// the bases; section 2.4 keeps the pose-space work on the anchors). Equal up to rounding to
/// rotation_times_decoded(R(m), d(m)) times g_c; the term of corner 2 is minus the sum of the others.
///
/// @param fields       context_face_fields
/// @param bases        #F rows of (anchor, weight) entries u_i(m)
/// @param weights      context_anchor_weights of the frame
/// @param R            #F skeletal rotations R(m)
/// @param terms        3#F by 3, out: rows 3m..3m+2 of the blocks' faces (others untouched)
/// @param block_begin  first block (faces kContextLanes * block_begin ...)
/// @param block_end    one past the last block, at most ceil(#F / kContextLanes)
/// @param kernel       kAuto: AVX2 where the CPU has it; kAvx2 on a CPU without it throws
///                     std::logic_error (tests call both builds explicitly)
void blend_context_faces(const ContextFaceFields& fields, const SparseWeights& bases,
                         const ContextAnchorWeights& weights, const std::vector<Eigen::Matrix3d>& R,
                         Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& terms, long block_begin,
                         long block_end, ContextKernel kernel = ContextKernel::kAuto);

}  // namespace deform
