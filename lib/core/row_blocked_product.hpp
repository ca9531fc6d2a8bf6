#pragma once
// A matrix product computed in fixed blocks of rows, so that a row of the result is the same bytes
// whichever rows are computed with it: the planar pipeline evaluates K = C M whole or, above
// --max-memory, a block of points at a time (blocks start at multiples of kProductRowBlock), and
// the frames must not depend on which. A single Eigen product over all rows gives no such promise:
// its kernels and cache blocking are chosen from the matrix sizes.
#include <Eigen/Core>

namespace deform {

/// Rows per product block; the planar pipeline's point blocks are multiples of it.
constexpr Eigen::Index kProductRowBlock = 256;

/// A B, rows in blocks of kProductRowBlock (the last one shorter), blocks in parallel.
/// @param A  m by k
/// @param B  k by n
/// @return   m by n
Eigen::MatrixXcd row_blocked_product(const Eigen::MatrixXcd& A, const Eigen::MatrixXcd& B);

}  // namespace deform
