#pragma once
// The vertices the Poisson stitch (eq. 2.3) holds fixed, which its pin mode decides: what the
// stitcher's reduced system removes, and what `deform validate` estimates the conditioning of.
#include <Eigen/Core>
#include <vector>

#include "skinning/poisson_stitch.hpp"

namespace deform {

/// The fixed vertices of the stitch: every pin with PinMode::kRootHandle; with kTranslation the first
/// pin (in `pins` order) of each connected component, which fixes the component's constant while the
/// translation is set afterwards from the centroid of its pins.
///
/// @param component  #V component ids, 0..C-1 (vertex_components)
/// @param pins       #P distinct vertex indices, at least one in every component
/// @param mode       the pin mode
/// @return           the fixed vertices: #P with kRootHandle, C with kTranslation (component order)
std::vector<int> poisson_fixed_vertices(const Eigen::VectorXi& component, const std::vector<int>& pins, PinMode mode);

}  // namespace deform
