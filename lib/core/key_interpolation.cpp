// Keyframe interpolation (key_interpolation.hpp).
#include "core/key_interpolation.hpp"

#include "core/error.hpp"

namespace deform {

bool parse_key_interpolation(const std::string& name, KeyInterpolation& out) {
  if (name == "linear") out = KeyInterpolation::kLinear;
  else if (name == "step") out = KeyInterpolation::kStep;
  else if (name == "smooth") out = KeyInterpolation::kSmooth;
  else return false;
  return true;
}

const char* key_interpolation_names() { return "linear, step or smooth"; }

namespace {

void check_keys(const std::vector<double>& frames, const std::vector<KeyInterpolation>& modes) {
  if (frames.empty()) throw InternalError("key_stencil", "no keys");
  if (!modes.empty() && modes.size() != frames.size())
    throw InternalError("key_stencil", std::to_string(modes.size()) + " modes for " + std::to_string(frames.size()) + " keys");
  for (size_t i = 1; i < frames.size(); ++i)
    if (!(frames[i] > frames[i - 1]))
      throw InternalError("key_stencil", "key " + std::to_string(i) + " does not come after key " + std::to_string(i - 1));
}

/// Catmull-Rom tangent at key i in value per frame, as weights on keys i-1, i, i+1 (one-sided at
/// the ends): m_i = (v_{i+1} - v_{i-1}) / (f_{i+1} - f_{i-1}).
void tangent_weights(const std::vector<double>& f, int i, double scale, int base, KeyStencil& s) {
  const int k = static_cast<int>(f.size());
  const int lo = i > 0 ? i - 1 : i, hi = i + 1 < k ? i + 1 : i;
  const double inv = scale / (f[static_cast<size_t>(hi)] - f[static_cast<size_t>(lo)]);
  s.weight[static_cast<size_t>(hi - base)] += inv;
  s.weight[static_cast<size_t>(lo - base)] -= inv;
}

}  // namespace

KeyStencil key_stencil(const std::vector<double>& frames, const std::vector<KeyInterpolation>& modes, double frame) {
  check_keys(frames, modes);
  KeyStencil s;
  const int k = static_cast<int>(frames.size());
  if (frame <= frames.front() || k == 1) return s.count = 1, s.index[0] = 0, s;
  if (frame >= frames.back()) return s.count = 1, s.index[0] = k - 1, s;
  int i = 1;
  while (frames[static_cast<size_t>(i)] < frame) ++i;
  const int a = i - 1;  // segment a -> i
  const KeyInterpolation mode = modes.empty() ? KeyInterpolation::kLinear : modes[static_cast<size_t>(a)];
  const double fa = frames[static_cast<size_t>(a)], fb = frames[static_cast<size_t>(i)];
  const double t = (frame - fa) / (fb - fa);
  if (mode == KeyInterpolation::kStep) return s.count = 1, s.index[0] = frame == fb ? i : a, s;
  if (mode == KeyInterpolation::kLinear) {
    s.count = 2, s.index = {{a, i, 0, 0}}, s.weight = {{1 - t, t, 0, 0}}, s.linear_t = t;
    return s;
  }
  // Cubic Hermite on [fa, fb]: h00 v_a + h10 (fb - fa) m_a + h01 v_b + h11 (fb - fa) m_b, with the
  // tangents spread over keys a-1 .. i+1 (stencil slots 0..3 = keys base .. base+3).
  const int base = a > 0 ? a - 1 : a;
  const int last = i + 1 < k ? i + 1 : i;
  s.count = last - base + 1;
  for (int c = 0; c < s.count; ++c) s.index[static_cast<size_t>(c)] = base + c;
  const double t2 = t * t, t3 = t2 * t, h = fb - fa;
  s.weight[static_cast<size_t>(a - base)] += 2 * t3 - 3 * t2 + 1;
  s.weight[static_cast<size_t>(i - base)] += -2 * t3 + 3 * t2;
  tangent_weights(frames, a, h * (t3 - 2 * t2 + t), base, s);
  tangent_weights(frames, i, h * (t3 - t2), base, s);
  return s;
}

}  // namespace deform
