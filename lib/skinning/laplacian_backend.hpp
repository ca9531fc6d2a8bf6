#pragma once
// Which library factors a constrained cotangent Laplacian (the Poisson stitcher's L_ff, the influence
// fields' free block): both give the same solution to rounding; they differ in time.

namespace deform {

/// Which library factors the constrained Laplacian. For the stitcher both give the same plain LDL^T
/// arrays (the solve and the stage cache do not care); they differ in time and rounding.
enum class PoissonBackend {
  kBySize,             ///< the faster one for the system's size (kCholmodFromFreeVertices)
  kSimplicialLdlt,     ///< Eigen's SimplicialLDLT, AMD ordering
  kCholmodSupernodal,  ///< CHOLMOD's supernodal Cholesky (poisson_stitch_cholmod.hpp)
};

/// From this many free vertices on, kBySize factors with CHOLMOD. Measured by
/// `nice build/scripts/bench/bench_poisson_scale` (docs/PERFORMANCE.md, "Skeletal precompute from
/// 26k to 2M vertices"; Debian's reference BLAS): SimplicialLDLT is faster up to 416k free vertices
/// (7.1 s vs 10.1 s), CHOLMOD from 1.66M (73 s vs 114 s; 2.0M: 100 s vs 131 s); the crossover is
/// between them, taken at 1M.
inline constexpr long kCholmodFromFreeVertices = 1000000;

/// The backend `requested` means for a system of `free_vertices` unknowns (kBySize resolved).
inline PoissonBackend resolve_backend(PoissonBackend requested, long free_vertices) {
  if (requested != PoissonBackend::kBySize) return requested;
  return free_vertices >= kCholmodFromFreeVertices ? PoissonBackend::kCholmodSupernodal : PoissonBackend::kSimplicialLdlt;
}

}  // namespace deform
