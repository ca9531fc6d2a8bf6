#pragma once
// The vertices the Poisson stitch (eq. 2.3) pins, the bone each follows, and the vertices it holds
// fixed, which its pin mode decides: what the stitcher's reduced system removes, and what
// `deform validate` estimates the conditioning of.
#include <Eigen/Core>
#include <vector>

#include "skinning/poisson_stitch.hpp"

namespace deform {

/// The pins of a Poisson stitch: which vertices, and whose bone transform moves each one.
struct StitchPins {
  std::vector<int> vertices;  ///< #P distinct vertex indices, ascending
  std::vector<int> bones;     ///< #P the bone whose transform places each pin (its handle's bone)
  /// Components pinned by their own dominant bone instead of the root (0 without part pins).
  int part_pinned = 0;
};

/// The pins of the stitch. Without `per_part`, the root bone's handle (the thesis; every component
/// must hold one of its vertices, the caller checks). With `per_part` (rig jobs: characters made of
/// several meshes and parts), every connected component that holds no vertex of the root handle is
/// pinned instead by the handle vertices of its dominant bone there: the bone with the most handle
/// vertices in that component (ties: the lowest bone index). Those pins move rigidly with their bone,
/// as the root handle does with the root; a handle vertex is one its bone dominates (harmonic weight 1;
/// the largest asset weight, within 0.9 of the bone's peak), so that is near where LBS puts it, up to
/// the other bones' share.
///
/// @param F         #F by 3 faces
/// @param handles   #V bone index or -1; every component holds a handle vertex when per_part
/// @param root      the root bone (its handle is pinned)
/// @param per_part  pin components without a root-handle vertex by their dominant bone
/// @return          the pins; without per_part exactly handle_vertices(handles, root), bones all root
/// @throws InternalError for a component with no handle vertex at all under per_part (the caller checks)
StitchPins stitch_pins(const Eigen::MatrixXi& F, const Eigen::VectorXi& handles, int root, bool per_part);

/// The pins of `pin: all-handles` (thesis 2.7): every handle vertex, each following its own bone.
/// The thesis names positional constraints on the handle vertices as the fix for the translational
/// gap between a limb and its joint (Fig. 2.7, "no examples"): gradients alone fix each limb only up
/// to a translation. Every component holding a handle vertex is pinned, so multi-part characters
/// need no part rule. The set is fixed at construction, so the system is factored once as before.
///
/// @param handles  #V bone index or -1
/// @return         the pins: every v with handles(v) >= 0 ascending, bones(k) = handles(v);
///                 part_pinned 0
StitchPins all_handle_pins(const Eigen::VectorXi& handles);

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
