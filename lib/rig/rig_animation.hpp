#pragma once
// A rig file's animations as plain data, and their sampling at job frames (issue 16).
//
// What assimp 5.2.5 gives: per animated node one aiNodeAnim with position, rotation and scaling keys
// (times in ticks, aiAnimation::mTicksPerSecond ticks a second, 0 when the file says nothing) and a
// pre/post behaviour (aiAnimBehaviour) for times outside the keys. Its keys carry NO interpolation
// mode: assimp interpolates positions and scales linearly and rotations by slerp. Its glTF importer
// drops the sampler's mode: a STEP sampler arrives as plain keys, a CUBICSPLINE one as its spline
// vertices only (the in and out tangents are discarded). read_rig therefore reads the samplers of a
// .gltf / .glb itself (rig_gltf_samplers.hpp) and gives each STEP channel kStep and each CUBICSPLINE
// channel kSmooth with the file's tangents (the glTF spec's Hermite; rotations normalised after);
// LINEAR channels keep assimp's keys as they are (linear / slerp, as glTF specifies). Every other
// format: linear / slerp, which is what assimp itself and Blender's importers do with these keys.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/key_interpolation.hpp"
#include "rig/rig_nodes.hpp"

namespace deform {

/// Keys of one 3-vector channel (translation or scale).
struct RigVectorKeys {
  std::vector<double> time;             ///< k strictly increasing key times, in ticks
  std::vector<Eigen::Vector3d> value;   ///< k values
  KeyInterpolation mode = KeyInterpolation::kLinear;
  /// A glTF CUBICSPLINE sampler (mode kSmooth): k in- and out-tangents a_i, b_i in value units per
  /// TICK (the file's per-second tangents divided by the tick rate), so that the segment from key i
  /// to i+1 with d = t_{i+1} - t_i ticks and s = (t - t_i) / d is the spec's Hermite
  /// (2s^3-3s^2+1) v_i + d (s^3-2s^2+s) b_i + (-2s^3+3s^2) v_{i+1} + d (s^3-s^2) a_{i+1}.
  /// Empty otherwise (kSmooth without tangents is the Catmull-Rom of core/key_interpolation).
  std::vector<Eigen::Vector3d> in_tangent, out_tangent;
};

/// Keys of one rotation channel.
struct RigQuatKeys {
  std::vector<double> time;                ///< k strictly increasing key times, in ticks
  std::vector<Eigen::Quaterniond> value;   ///< k unit quaternions
  KeyInterpolation mode = KeyInterpolation::kLinear;  ///< kLinear = slerp
  /// glTF CUBICSPLINE (mode kSmooth): k tangents per tick in Quaterniond::coeffs() order (x y z w);
  /// the Hermite of RigVectorKeys on the four components, then normalised (glTF spec). Else empty.
  std::vector<Eigen::Vector4d> in_tangent, out_tangent;
};

/// What a channel does outside its keys (aiAnimBehaviour). DEFAULT, CONSTANT and LINEAR all hold the
/// nearest key: assimp's importers set DEFAULT on every channel, and holding is what assimp's viewer
/// and Blender do (no importer of assimp 5.2.5 sets LINEAR). REPEAT wraps the time into the keys.
enum class RigBehaviour { kConstant, kRepeat };

/// One animated node: its local transform is translate(p) * rotate(q) * scale(s) at each time.
/// A component without keys keeps the node's static value of that component.
struct RigChannel {
  int node = -1;  ///< index into RigNodes
  RigVectorKeys position, scaling;
  RigQuatKeys rotation;
  RigBehaviour pre = RigBehaviour::kConstant, post = RigBehaviour::kConstant;
};

/// One animation of the file.
struct RigAnimation {
  std::string name;                 ///< may be empty (glTF animations without a name)
  double duration_ticks = 0;        ///< aiAnimation::mDuration
  double ticks_per_second = 25;     ///< the file's value, 25 when it gives 0 (assimp's convention)
  double frame_rate = 0;            ///< the file's frame rate when it states one (FBX: assimp counts its
                                    ///< ticks in the file's frames), else 0
  std::vector<RigChannel> channels;
  double duration_seconds() const { return duration_ticks / ticks_per_second; }
};

/// Index of the animation `choice` names: empty = the first; a decimal index; else a name.
///
/// @param animations  the file's animations
/// @param choice      "" | "2" | "Walk"
/// @param source      the rig file, for messages
/// @return            0-based index
/// @throws InputError when the file has no animation, or none matches (the message lists them all)
int choose_animation(const std::vector<RigAnimation>& animations, const std::string& choice, const std::string& source);

/// "0 'Walk' (1.5 s at 24 ticks/s), 1 ..." for messages and `deform validate`.
std::string describe_animations(const std::vector<RigAnimation>& animations);

/// Number of job frames that cover the animation at `fps`: n = 1..N with t = (n - 1) / fps, the
/// last frame at or before the animation's end: N = floor(duration_seconds * fps + 1e-9) + 1.
///
/// @param animation  the animation
/// @param fps        job frames per second (> 0)
/// @param source     the rig file, for messages
/// @throws InputError when N > 1e6 (issue 16: such a job is refused, not run for days)
int animation_frame_count(const RigAnimation& animation, double fps, const std::string& source);

/// Every node's local transform at animation time `seconds`.
///
/// @param nodes      #N nodes (their static local transforms for nodes without a channel)
/// @param animation  the animation
/// @param seconds    animation time in seconds
/// @return           #N local transforms
std::vector<Eigen::Affine3d> sample_node_locals(const RigNodes& nodes, const RigAnimation& animation, double seconds);

/// Interpolated value of a vector channel at time `ticks` (the channel must have >= 1 key).
Eigen::Vector3d sample_vector_keys(const RigVectorKeys& keys, double ticks);

/// Interpolated value of a rotation channel at time `ticks` (slerp, step, or a spline; >= 1 key).
Eigen::Quaterniond sample_quat_keys(const RigQuatKeys& keys, double ticks);

/// Map an animation time in seconds to channel ticks by the channel's pre / post behaviour.
///
/// @param channel    the channel (its keys' first and last times)
/// @param ticks      time in ticks
/// @return           the time at which to evaluate the keys
double channel_time(const RigChannel& channel, double ticks);

}  // namespace deform
