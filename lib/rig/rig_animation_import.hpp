#pragma once
// The file's animations as RigAnimation data (what assimp gives: rig_animation.hpp). Only lib/rig
// includes this header.
#include <assimp/scene.h>
#include <string>
#include <vector>

#include "rig/rig_animation.hpp"
#include "rig/rig_scene.hpp"

namespace deform {

/// Convert every animation of the scene. Channels naming no node are dropped with a warning; keys
/// at equal times keep the last one (assimp's importers emit such pairs at cuts).
///
/// @param scene     the scene
/// @param ix        its index (node names -> nodes)
/// @param fbx       the file is FBX: its ticks are its frames, so the tick rate is its frame rate
/// @param warnings  out: dropped channels
/// @param source    the file, for messages
/// @throws InputError for a key that is not finite (naming the animation, node and channel)
std::vector<RigAnimation> import_animations(const aiScene& scene, const RigSceneIndex& ix, bool fbx,
                                            std::vector<std::string>& warnings, const std::string& source);

}  // namespace deform
