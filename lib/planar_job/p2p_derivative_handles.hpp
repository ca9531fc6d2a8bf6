#pragma once
// Derivative handles of `"method": "p2p"` (thesis 3.3.2): some control points also prescribe g' there,
// a rotation and a scale, as soft rows of p2p's least squares (p2p_matrix with derivative points).
// Job fields: `"derivatives": {"controls": [i, ...], "weight": mu}` names the controls, and a key's
// `"derivatives": [{"rotate": degrees, "scale": s}, ...]` gives one entry per named control (a key
// without it: rotate 0, scale 1, the rest derivative). Off by default: no field, no handle.
#include <Eigen/Core>
#include <vector>

#include "core/content_hash.hpp"
#include "planar_job/planar_method.hpp"

namespace deform {

struct P2PDerivativeHandles {
  std::vector<int> controls;  ///< m indices into the job's "controls", each once
  double weight = 1;          ///< mu of p2p_matrix, > 0
  /// per key, 2 m values: log(scale_j) then rotation_j in radians, blended per frame by the key
  /// interpolation (so a scale stays positive and a rotation of 1080 degrees passes through 3 turns)
  std::vector<Eigen::VectorXd> keyed;
};

/// Read "derivatives" from fields.top and every key. Nothing given: m = 0 (and no key may carry
/// "derivatives"). @param p the number of control points
/// @throws JobError at the field: an index out of range or repeated, a weight not > 0, a key's list
///         of another length than "controls", a scale not > 0 (zero, negative or not finite)
P2PDerivativeHandles read_p2p_derivative_handles(PlanarMethodFields& fields, int p);

/// The prescribed derivatives d_j = scale_j e^{i rotation_j} at `frame` (m values).
Eigen::VectorXcd p2p_derivatives_at(const P2PDerivativeHandles& h, const PlanarKeyTimes& times, double frame);

/// Adds the handles (controls and weight) to a cache key; nothing when there is none, so a job
/// without handles keeps its key.
void hash_p2p_derivative_handles(const P2PDerivativeHandles& h, ContentHash& key);

}  // namespace deform
