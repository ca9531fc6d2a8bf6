#pragma once
// Keyframe interpolation shared by every key kind (skeletal rotation, translation and scale keys,
// planar cage and control keys, conformal angle keys): which keys a frame blends and with what
// weights. The segment from key i to key i+1 takes key i's mode, as an animation curve's key sets
// its outgoing segment (glTF samplers, DCC curves). Values are held before the first key and after
// the last.
#include <array>
#include <string>
#include <vector>

namespace deform {

enum class KeyInterpolation {
  kLinear,  ///< (1 - t) v_i + t v_{i+1}: the default, and what every job did before modes existed
  kStep,    ///< v_i until the next key's frame
  kSmooth,  ///< cubic Hermite with Catmull-Rom tangents on the key frames (C1; one-sided at the ends)
};

/// The mode named `name` (linear | step | smooth); false for another name.
bool parse_key_interpolation(const std::string& name, KeyInterpolation& out);

/// The names parse_key_interpolation takes, for error messages ("linear, step or smooth").
const char* key_interpolation_names();

/// Up to four keys and their weights: value(frame) = sum_k weight[k] * values[index[k]].
struct KeyStencil {
  std::array<int, 4> index{{0, 0, 0, 0}};
  std::array<double, 4> weight{{0, 0, 0, 0}};
  int count = 0;
  /// For kLinear between two keys: t of (1 - t) v_i + t v_{i+1}, so that a linear blend is formed
  /// exactly as before (interpolate_keyed); -1 otherwise.
  double linear_t = -1;
};

/// The stencil of `frame` over keys at strictly increasing `frames`.
///
/// @param frames  k >= 1 strictly increasing key frames
/// @param modes   k modes (mode of the segment leaving each key), or empty for all kLinear
/// @param frame   frame to evaluate
/// @throws InternalError for no keys, frames not increasing, or a modes size other than 0 or k (the
///         job parsers refuse what users give)
KeyStencil key_stencil(const std::vector<double>& frames, const std::vector<KeyInterpolation>& modes, double frame);

/// Interpolate vector-valued keys (Eigen vectors or matrices of one shape) at `frame`. A linear
/// segment is formed as (1 - t) * a + t * b, exactly the arithmetic of the linear-only code before
/// modes existed, so jobs without modes keep their bytes.
template <class Value>
Value interpolate_keyed(const std::vector<double>& frames, const std::vector<Value>& values,
                        const std::vector<KeyInterpolation>& modes, double frame) {
  const KeyStencil s = key_stencil(frames, modes, frame);
  if (s.count == 1) return values[static_cast<size_t>(s.index[0])];
  if (s.linear_t >= 0) {
    const double t = s.linear_t;
    return (1 - t) * values[static_cast<size_t>(s.index[0])] + t * values[static_cast<size_t>(s.index[1])];
  }
  Value out = s.weight[0] * values[static_cast<size_t>(s.index[0])];
  for (int k = 1; k < s.count; ++k) out += s.weight[k] * values[static_cast<size_t>(s.index[k])];
  return out;
}

}  // namespace deform
