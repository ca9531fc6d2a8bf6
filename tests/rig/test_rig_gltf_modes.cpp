// glTF sampler modes that assimp drops (STEP, CUBICSPLINE), read by read_rig from the file itself.
// The test writes its own glTF files (a two-joint skinned triangle) with known channels, in the three
// containers read_rig must read (.gltf with a base64 data: URI, .gltf with an external .bin, .glb),
// with an interleaved buffer view (byteStride) and accessors at byte offsets, and checks the sampled
// node transforms against closed forms: STEP holds each key; a CUBICSPLINE whose tangents are a cubic
// polynomial's derivatives reproduces the polynomial; a rotation spline equals the glTF spec's Hermite
// of the raw components, normalised, written out below.
// (Blender 3.4's glTF importer is no oracle here: between keys its CUBICSPLINE curves leave the spec's
// Hermite, e.g. the scale polynomial's y at t = 1/24 s is 0.98776, Blender's 0.99815; keys and STEP agree.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "rig/rig_animation.hpp"
#include "rig/rig_asset.hpp"
#include "rig_assets.hpp"
#include "support/scratch.hpp"

using namespace deform;
using deform_test::ScratchDir;
using nlohmann::json;

namespace {

using Bytes = std::vector<unsigned char>;

/// A minimal glTF writer: one buffer, views and accessors appended.
struct GltfBuilder {
  json doc = {{"asset", {{"version", "2.0"}}}, {"bufferViews", json::array()}, {"accessors", json::array()}};
  Bytes bin;
  /// A view over `data` (padded to 4 bytes); stride 0 = tightly packed.
  int view(const void* data, size_t bytes, size_t stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  int accessor(int view, size_t offset, int component, size_t count, const char* type) {
    doc["accessors"].push_back({{"bufferView", view}, {"byteOffset", offset}, {"componentType", component}, {"count", count}, {"type", type}});
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  int floats(const std::vector<float>& f, const char* type, size_t per) {
    return accessor(view(f.data(), f.size() * 4), 0, 5126, f.size() / per, type);
  }
};

std::string base64(const Bytes& b) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < b.size(); i += 3) {
    const uint32_t n = uint32_t(b[i]) << 16 | (i + 1 < b.size() ? uint32_t(b[i + 1]) << 8 : 0) | (i + 2 < b.size() ? b[i + 2] : 0);
    out += a[n >> 18 & 63];
    out += a[n >> 12 & 63];
    out += i + 1 < b.size() ? a[n >> 6 & 63] : '=';
    out += i + 2 < b.size() ? a[n & 63] : '=';
  }
  return out;
}

// The channels' data (float, as the file stores them).
const std::vector<float> kTimes = {0, 0.5f, 1.25f, 2};
const std::vector<float> kStep = {0, 0, 0, 1, 0, 0, 1, 2, 0, -1, 2, 3};  // 4 translations
/// p(t) per component: the scale channel's polynomial.
Eigen::Vector3d poly(double t) { return {1 + 0.2 * t - 0.1 * t * t + 0.05 * t * t * t, 1 - 0.3 * t + 0.15 * t * t, 0.5 + 0.25 * t * t * t}; }
Eigen::Vector3d dpoly(double t) { return {0.2 - 0.2 * t + 0.15 * t * t, -0.3 + 0.3 * t, 0.75 * t * t}; }
const std::vector<float> kRotTimes = {0, 1, 2};
// (in, value, out) triples, x y z w; values unit, tangents arbitrary
const std::vector<float> kRot = {0, 0, 0, 0,          0, 0, 0, 1,           0.4f, 0.1f, 0, 0,
                                 -0.2f, 0.3f, 0.1f, 0, 0, 0.6f, 0, 0.8f,    0.1f, -0.5f, 0.2f, 0.1f,
                                 0.3f, 0, 0.2f, 0,    0.6f, 0, 0, 0.8f,     0, 0, 0, 0};

/// A two-joint skinned triangle with a STEP translation and a CUBICSPLINE scale on joint "root"
/// (node 1), a CUBICSPLINE rotation and a LINEAR translation on the unnamed joint (node 2).
GltfBuilder character() {
  GltfBuilder g;
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const unsigned char joints[12] = {0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0};
  const std::vector<float> w = {0.5f, 0.5f, 0, 0, 0.3f, 0.7f, 0, 0, 1, 0, 0, 0};
  std::vector<float> ibm(32, 0);
  for (int m = 0; m < 2; ++m) for (int d = 0; d < 4; ++d) ibm[size_t(16 * m + 5 * d)] = 1;
  const int ap = g.floats(pos, "VEC3", 3), aw = g.floats(w, "VEC4", 4), ai = g.floats(ibm, "MAT4", 16);
  const int aj = g.accessor(g.view(joints, 12), 0, 5121, 3, "VEC4");
  g.doc["accessors"][ap]["min"] = {0, 0, 0};
  g.doc["accessors"][ap]["max"] = {1, 1, 0};
  // Times of both samplers in one view, the second at a byte offset; the step values interleaved
  // with padding (byteStride 24) in a view that starts at an offset of the buffer.
  std::vector<float> times = kTimes;
  times.insert(times.end(), kRotTimes.begin(), kRotTimes.end());
  const int tv = g.view(times.data(), times.size() * 4);
  const int t4 = g.accessor(tv, 0, 5126, 4, "SCALAR"), t3 = g.accessor(tv, 16, 5126, 3, "SCALAR");
  std::vector<float> inter;
  for (size_t k = 0; k < 4; ++k) inter.insert(inter.end(), {kStep[3 * k], kStep[3 * k + 1], kStep[3 * k + 2], 9, 9, 9});
  const int sv = g.view(inter.data(), inter.size() * 4, 24);
  const int as = g.accessor(sv, 0, 5126, 4, "VEC3");
  std::vector<float> scale;
  for (float t : kTimes)
    for (const Eigen::Vector3d& v : {dpoly(t), poly(t), dpoly(t)}) scale.insert(scale.end(), {float(v(0)), float(v(1)), float(v(2))});
  const int ac = g.floats(scale, "VEC3", 3), ar = g.floats(kRot, "VEC4", 4);
  const int al = g.floats({0, 1, 0, 0, 2, 0}, "VEC3", 3), tl = g.accessor(tv, 16, 5126, 2, "SCALAR");  // times 0, 1
  json attributes = {{"POSITION", ap}, {"JOINTS_0", aj}, {"WEIGHTS_0", aw}};
  json primitive = {{"attributes", attributes}};
  g.doc["meshes"] = json::array({json{{"primitives", json::array({primitive})}}});
  g.doc["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", ai}}};
  g.doc["nodes"] = {{{"name", "skin"}, {"mesh", 0}, {"skin", 0}}, {{"name", "root"}, {"children", {2}}}, {{"translation", {0, 1, 0}}}};
  g.doc["scenes"] = {{{"nodes", {0, 1}}}};
  g.doc["scene"] = 0;
  g.doc["animations"] = {{{"name", "modes"},
                          {"samplers", {{{"input", t4}, {"output", as}, {"interpolation", "STEP"}},
                                        {{"input", t4}, {"output", ac}, {"interpolation", "CUBICSPLINE"}},
                                        {{"input", t3}, {"output", ar}, {"interpolation", "CUBICSPLINE"}},
                                        {{"input", tl}, {"output", al}}}},
                          {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}},
                                        {{"sampler", 1}, {"target", {{"node", 1}, {"path", "scale"}}}},
                                        {{"sampler", 2}, {"target", {{"node", 2}, {"path", "rotation"}}}},
                                        {{"sampler", 3}, {"target", {{"node", 2}, {"path", "translation"}}}}}}}};
  return g;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// Write `g` as "data" (.gltf, base64 URI), "bin" (.gltf + .bin) or "glb"; returns the path.
std::string write_gltf(GltfBuilder g, const ScratchDir& dir, const std::string& how) {
  g.doc["buffers"] = {{{"byteLength", g.bin.size()}}};
  if (how == "data") g.doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(g.bin);
  if (how == "bin") {
    g.doc["buffers"][0]["uri"] = "modes.bin";
    std::ofstream(dir / "modes.bin", std::ios::binary).write(reinterpret_cast<const char*>(g.bin.data()), long(g.bin.size()));
  }
  if (how != "glb") {
    const std::string path = (dir / ("c-" + how + ".gltf")).string();
    write_text(path, g.doc.dump());
    return path;
  }
  std::string js = g.doc.dump();
  while (js.size() % 4) js += ' ';
  while (g.bin.size() % 4) g.bin.push_back(0);
  auto u32 = [](std::string& s, uint32_t v) { for (int i = 0; i < 4; ++i) s += char(v >> (8 * i) & 0xFF); };
  std::string out;
  u32(out, 0x46546C67u), u32(out, 2), u32(out, uint32_t(12 + 8 + js.size() + 8 + g.bin.size()));
  u32(out, uint32_t(js.size())), u32(out, 0x4E4F534Au), out += js;
  u32(out, uint32_t(g.bin.size())), u32(out, 0x004E4942u), out.append(g.bin.begin(), g.bin.end());
  write_text((dir / "c.glb").string(), out);
  return (dir / "c.glb").string();
}

/// Local translation, rotation and scale of node `name` at `seconds`.
void local_at(const RigAsset& a, const std::string& name, double seconds, Eigen::Vector3d& p, Eigen::Quaterniond& q, Eigen::Vector3d& s) {
  const int n = find_node(a.nodes, name);
  REQUIRE(n >= 0);
  const Eigen::Affine3d L = sample_node_locals(a.nodes, a.animations.at(0), seconds)[size_t(n)];
  p = L.translation();
  s = L.linear().colwise().norm().transpose();
  q = Eigen::Quaterniond(Eigen::Matrix3d(L.linear() * s.cwiseInverse().asDiagonal()));
}

/// The glTF spec's CUBICSPLINE rotation at t (seconds) from kRot / kRotTimes, normalised.
Eigen::Quaterniond spec_rotation(double t) {
  size_t k = t >= kRotTimes[1] ? 1 : 0;
  const double td = kRotTimes[k + 1] - kRotTimes[k], u = (t - kRotTimes[k]) / td;
  auto at = [](size_t key, size_t part) { return Eigen::Vector4d(kRot[12 * key + 4 * part], kRot[12 * key + 4 * part + 1], kRot[12 * key + 4 * part + 2], kRot[12 * key + 4 * part + 3]); };
  const Eigen::Vector4d c = (2 * u * u * u - 3 * u * u + 1) * at(k, 1) + td * (u * u * u - 2 * u * u + u) * at(k, 2) +
                            (-2 * u * u * u + 3 * u * u) * at(k + 1, 1) + td * (u * u * u - u * u) * at(k + 1, 0);
  return Eigen::Quaterniond(c(3), c(0), c(1), c(2)).normalized();
}

}  // namespace

TEST_CASE("rig: glTF STEP holds its keys, CUBICSPLINE follows the spec's Hermite, in .gltf (data: URI, .bin) and .glb") {
  ScratchDir dir("gltf-modes");
  for (const std::string how : {"data", "bin", "glb"}) {
    INFO("container " << how);
    const RigAsset a = read_rig(write_gltf(character(), dir, how));
    for (const std::string& w : a.warnings) FAIL_CHECK("warning: " << w);
    REQUIRE(a.animations.size() == 1);
    double worst_step = 0, worst_poly = 0, worst_rot = 0, worst_lin = 0;
    for (int i = 0; i <= 100; ++i) {
      const double t = 2.0 * i / 100 + 0.0031;  // off the keys, past the end at the last
      Eigen::Vector3d p, s;
      Eigen::Quaterniond q;
      local_at(a, "root", t, p, q, s);
      size_t k = 0;
      while (k + 1 < kTimes.size() && kTimes[k + 1] <= t) ++k;
      worst_step = std::max(worst_step, (p - Eigen::Vector3d(kStep[3 * k], kStep[3 * k + 1], kStep[3 * k + 2])).norm());
      worst_poly = std::max(worst_poly, (s - poly(std::min(t, 2.0))).norm());
      local_at(a, "nodes[2]", t, p, q, s);  // assimp 5.2.5 names the unnamed node 2 by its id
      worst_rot = std::max(worst_rot, q.angularDistance(spec_rotation(std::min(t, 2.0))));
      worst_lin = std::max(worst_lin, (p - Eigen::Vector3d(0, 1 + std::min(t, 1.0), 0)).norm());
    }
    CHECK(worst_step == 0);
    CHECK(worst_poly < 1e-6);  // float keys and tangents
    CHECK(worst_rot < 1e-6);
    CHECK(worst_lin < 1e-6);
    for (const RigChannel& c : a.animations[0].channels) {
      const bool root = a.nodes.name[size_t(c.node)] == "root";
      CHECK(c.position.mode == (root ? KeyInterpolation::kStep : KeyInterpolation::kLinear));
      if (root) CHECK(c.scaling.mode == KeyInterpolation::kSmooth);
      if (!root) CHECK(c.rotation.out_tangent.size() == 3);
    }
  }
}

TEST_CASE("rig: a CUBICSPLINE without its tangents is refused, naming the sampler") {
  ScratchDir dir("gltf-modes-bad");
  GltfBuilder g = character();
  g.doc["animations"][0]["samplers"][1]["output"] = g.floats({1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4}, "VEC3", 3);
  CHECK_THROWS_WITH(read_rig(write_gltf(g, dir, "data")),
                    Catch::Contains("c-data.gltf") && Catch::Contains("animations[0].samplers[1]") && Catch::Contains("needs 3 a key"));
}

TEST_CASE("rig: simple_skin.gltf is LINEAR: its keys are assimp's, with no mode or tangent added") {
  RIG_MODEL_OR_SKIP(path, "glTF2/simple_skin/simple_skin.gltf");
  const RigAsset a = read_rig(path);
  REQUIRE(!a.animations.empty());
  for (const RigChannel& c : a.animations[0].channels) {
    CHECK(c.rotation.mode == KeyInterpolation::kLinear);
    CHECK(c.rotation.out_tangent.empty());
    CHECK(c.position.mode == KeyInterpolation::kLinear);
  }
}
