#pragma once
// Small synthetic inputs for the robustness suite: a closed tube along x with two bones, as OBJ / OFF /
// ASCII PLY text, its TGF skeleton, handle and pose DMATs, and a job naming them.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace robust {

/// Closed tube: `rings` rings of `seg` vertices from x = 0 to x = 2, radius 0.3, with a centre
/// vertex capping each end. Vertices ring by ring, then the two caps.
struct Tube {
  int seg = 8, rings = 9;
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> f;  // 0-based
  Tube() {
    const double pi = 3.14159265358979323846;
    for (int r = 0; r < rings; ++r)
      for (int s = 0; s < seg; ++s)
        v.push_back({2.0 * r / (rings - 1), 0.3 * std::cos(2 * pi * s / seg), 0.3 * std::sin(2 * pi * s / seg)});
    const int c0 = static_cast<int>(v.size()), c1 = c0 + 1;
    v.push_back({0, 0, 0});
    v.push_back({2, 0, 0});
    for (int r = 0; r + 1 < rings; ++r)
      for (int s = 0; s < seg; ++s) {
        const int a = r * seg + s, b = r * seg + (s + 1) % seg, c = a + seg, d = b + seg;
        f.push_back({a, b, d});
        f.push_back({a, d, c});
      }
    for (int s = 0; s < seg; ++s) {
      f.push_back({c0, (s + 1) % seg, s});
      const int o = (rings - 1) * seg;
      f.push_back({c1, o + s, o + (s + 1) % seg});
    }
  }
  static std::string num(double x) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", x);
    return b;
  }
  std::string obj() const {
    std::string s = "# tube\n";
    for (const auto& p : v) s += "v " + num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
    for (const auto& t : f)
      s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
    return s;
  }
  std::string off() const {
    std::string s = "OFF\n" + std::to_string(v.size()) + " " + std::to_string(f.size()) + " 0\n";
    for (const auto& p : v) s += num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
    for (const auto& t : f)
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    return s;
  }
  std::string ply() const {
    std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(v.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(f.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto& p : v) s += num(p[0]) + " " + num(p[1]) + " " + num(p[2]) + "\n";
    for (const auto& t : f)
      s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    return s;
  }
  /// Bone 0 holds the vertices with x < 0.3, bone 1 those with x > 1.7.
  std::string handles_dmat() const {
    std::string s = "1 " + std::to_string(v.size()) + "\n";
    for (const auto& p : v) s += (p[0] < 0.3 ? "0" : p[0] > 1.7 ? "1" : "-1") + std::string("\n");
    return s;
  }
};

inline std::string tube_tgf() { return "1 0 0 0\n2 1 0 0\n3 2 0 0\n#\n1 2\n2 3\n#\n"; }

/// Three frames of two bones: identity, bone 1 bent 45 degrees about z, bent 90 degrees.
inline std::string tube_pose_dmat() {
  const double s45 = std::sin(3.14159265358979 / 8), c45 = std::cos(3.14159265358979 / 8);
  const double s90 = std::sin(3.14159265358979 / 4), c90 = std::cos(3.14159265358979 / 4);
  const double q[6][4] = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, s45, c45}, {0, 0, 0, 1}, {0, 0, s90, c90}};
  std::string s = "4 6\n";
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 6; ++r) s += Tube::num(q[r][c]) + "\n";
  return s;
}

inline nlohmann::json tube_job(const std::string& rest = "rest.obj") {
  return {{"kind", "skeletal"},
          {"rest", rest},
          {"skeleton", "skeleton.tgf"},
          {"handles", "handles.dmat"},
          {"poses", {{"dmat", "pose.dmat"}}},
          {"output", {{"mesh", "out/tube.####.obj"}, {"report", "out/report.json"}}}};
}

}  // namespace robust
