#pragma once
// The anchor of `"method": "conformal"` (thesis 4.3.3: the three global degrees of freedom): the job's
// `"anchor": {"point", "target", "scale"}` puts f(point) = target with |f'(point)| = scale. A key may
// carry `"anchor": {"target": [x, y], "scale": s}` of its own, so that a handle-driven animation moves
// and scales the shape over time; a key without it takes the job's. The point stays the job's: the
// precompute evaluates the coordinates there.
#include <complex>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "planar_job/planar_method.hpp"

namespace deform {

struct ConformalAnchor {
  std::optional<std::complex<double>> point;  ///< none: the placement fits a cage instead
  std::complex<double> target;                ///< the job's target (default: the point)
  double scale = 1;                           ///< the job's |f'| at the point, > 0
  /// per key [Re target, Im target, log scale], when some key carries "anchor"; empty otherwise (then
  /// every frame uses target and scale as they are, bit for bit). The scale blends in its logarithm,
  /// so it stays positive under any interpolation mode and halfway between 1 and 4 is 2.
  std::vector<Eigen::Vector3d> keyed;
};

/// Read the job's "anchor" and every key's "anchor".
/// @throws JobError at the field: a scale not > 0, a key's anchor without the job's anchor point, a
///         key's "point" (the point cannot be keyed)
ConformalAnchor read_conformal_anchor(PlanarMethodFields& fields);

/// The anchor's target and scale at `frame` (the job's when no key carries an anchor).
void conformal_anchor_at(const ConformalAnchor& a, const PlanarKeyTimes& times, double frame,
                         std::complex<double>& target, double& scale);

}  // namespace deform
