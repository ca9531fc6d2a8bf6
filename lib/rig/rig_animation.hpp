#pragma once
// A rig file's animations as plain data, and their sampling at job frames (issue 16).
//
// What assimp 5.2.5 gives: per animated node one aiNodeAnim with position, rotation and scaling keys
// (times in ticks, aiAnimation::mTicksPerSecond ticks a second, 0 when the file says nothing) and a
// pre/post behaviour (aiAnimBehaviour) for times outside the keys. Its keys carry NO interpolation
// mode: assimp interpolates positions and scales linearly and rotations by slerp. Its glTF importer
// drops the sampler's mode: a STEP sampler arrives as plain keys, a CUBICSPLINE one as its spline
// vertices only (the in and out tangents are discarded). read_rig does not (yet) recover the glTF
// sampler modes from the file's JSON: every channel is imported as kLinear (linear / slerp), which
// is exact for LINEAR samplers, and for STEP and CUBICSPLINE samplers differs from the file between
// keys (equal at the keys). RigVectorKeys / RigQuatKeys carry a mode so that such a reader can set
// kStep or kSmooth; the sampling below already honours them. Every other format: linear / slerp,
// which is what assimp itself and Blender's importers do with these keys.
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
};

/// Keys of one rotation channel.
struct RigQuatKeys {
  std::vector<double> time;                ///< k strictly increasing key times, in ticks
  std::vector<Eigen::Quaterniond> value;   ///< k unit quaternions
  KeyInterpolation mode = KeyInterpolation::kLinear;  ///< kLinear = slerp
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

/// Interpolated value of a rotation channel at time `ticks` (slerp; >= 1 key).
Eigen::Quaterniond sample_quat_keys(const RigQuatKeys& keys, double ticks);

/// Map an animation time in seconds to channel ticks by the channel's pre / post behaviour.
///
/// @param channel    the channel (its keys' first and last times)
/// @param ticks      time in ticks
/// @return           the time at which to evaluate the keys
double channel_time(const RigChannel& channel, double ticks);

}  // namespace deform
