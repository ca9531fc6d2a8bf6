#pragma once
// A chapter-4 precompute as stage-cache matrices: the conformal method's refined cage, samples,
// Hilbert coordinates and prefactored antiderivative system are stored in the cached blob, so a farm
// task reuses them instead of refactoring (the coordinates at the shape points travel as K).
#include <string>

#include "conformal/conformal_map.hpp"
#include "core/blob.hpp"

namespace deform {

/// Store everything of `pre` but pre.coords (the pipeline stores those as K), entries prefixed by `prefix`.
void put_conformal_precompute(Blob& blob, const std::string& prefix, const ConformalPrecompute& pre);

/// The precompute back, without coords.
ConformalPrecompute get_conformal_precompute(const Blob& blob, const std::string& prefix);

/// Why the precompute stored under `prefix` cannot be one of an n-vertex cage, or "": each entry of
/// its type, shape (k samples, s functions, p singular vertices, one anchor row or none) and finite.
std::string conformal_precompute_mismatch(const Blob& blob, const std::string& prefix, int n);

}  // namespace deform
