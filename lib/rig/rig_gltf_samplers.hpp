#pragma once
// The interpolation modes of a glTF 2.0 file's animation samplers, which assimp 5.2.5 drops
// (rig_animation.hpp). read_rig reads them from the file itself for .gltf and .glb: the JSON (a .glb's
// JSON chunk), the buffers (a .glb's BIN chunk, data: URIs in base64, or files beside the .gltf) and
// the accessors (float, or normalised integers for rotations; byteOffset and byteStride honoured).
// Only lib/rig includes this header.
#include <string>
#include <vector>

#include "core/key_interpolation.hpp"
#include "rig/rig_animation.hpp"

namespace deform {

/// One glTF channel whose sampler is STEP or CUBICSPLINE (LINEAR ones are what assimp gives).
struct GltfModeChannel {
  int animation = -1;                 ///< index in the file's "animations" (= assimp's order)
  std::string node_name;              ///< the target node as assimp names it: its name, else "nodes[<index>]" (assimp 5.2.5)
  std::string path;                   ///< "translation" | "rotation" | "scale"
  KeyInterpolation mode = KeyInterpolation::kStep;  ///< kStep (STEP) or kSmooth (CUBICSPLINE)
  std::vector<float> input;           ///< k key times in seconds
  std::vector<double> output;         ///< k * c (STEP) or 3k * c (CUBICSPLINE: in, value, out) values, c = 3 or 4
  int components = 3;                 ///< c: 4 for rotations (x y z w)
  std::string where;                  ///< JSON path of the sampler, for messages
};

/// True for a path ending in .gltf or .glb (any case).
bool is_gltf_path(const std::string& path);

/// The STEP and CUBICSPLINE channels of a .gltf / .glb file, with their keys read from its buffers.
///
/// @param path  the file
/// @return      the channels, in file order
/// @throws InputError naming the file and JSON path: unreadable JSON or buffers, an accessor out of its
///         buffer, a component type or element type a sampler may not have, key counts that disagree
std::vector<GltfModeChannel> read_gltf_mode_channels(const std::string& path);

/// Give the imported animations the file's STEP and CUBICSPLINE channels: the keys of that component
/// are replaced by the sampler's (times as assimp computes them, float seconds * 1000.f, in its
/// 1000 ticks a second; rotations normalised; tangents per tick), with the sampler's mode. A channel
/// naming a node read_rig does not know is skipped with a warning.
///
/// @param channels    from read_gltf_mode_channels
/// @param nodes       #N the scene's nodes (names as assimp gives them)
/// @param animations  in/out: the file's animations as import_animations made them
/// @param warnings    out: skipped channels
/// @param source      the file, for messages
/// @throws InputError for keys that are not finite, times that go backwards, or a zero quaternion
void apply_gltf_mode_channels(const std::vector<GltfModeChannel>& channels, const RigNodes& nodes,
                              std::vector<RigAnimation>& animations, std::vector<std::string>& warnings,
                              const std::string& source);

}  // namespace deform
