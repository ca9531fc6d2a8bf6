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

/// From this many free vertices on, kBySize factors with CHOLMOD: the crossover of the two backends
/// lies between 416k and 1.66M (docs/PERFORMANCE.md, "Skeletal precompute from 26k to 2M").
inline constexpr long kCholmodFromFreeVertices = 1000000;

/// The backend `requested` means for a system of `free_vertices` unknowns (kBySize resolved).
inline PoissonBackend resolve_backend(PoissonBackend requested, long free_vertices) {
  if (requested != PoissonBackend::kBySize) return requested;
  return free_vertices >= kCholmodFromFreeVertices ? PoissonBackend::kCholmodSupernodal : PoissonBackend::kSimplicialLdlt;
}

}  // namespace deform
