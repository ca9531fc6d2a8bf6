// The .glb of a sequence, read back by an independent reader written here from the glTF 2.0
// specification (header, chunks, accessors), not by the writer's code.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "gltf/glb_sequence.hpp"
#include "mesh/vertex_normals.hpp"

using namespace deform;

namespace {

uint32_t u32(const std::string& b, size_t at) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data() + at);
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

struct Glb {
  nlohmann::json doc;
  std::string bin;
  /// Accessor `i` as floats (count x components).
  std::vector<float> floats(int i) const {
    const auto& a = doc["accessors"][i];
    const auto& v = doc["bufferViews"][a["bufferView"].get<int>()];
    REQUIRE(a["componentType"] == 5126);
    const size_t n = a["count"].get<size_t>() * (a["type"] == "SCALAR" ? 1 : a["type"] == "VEC2" ? 2 : 3);
    REQUIRE(v["byteLength"].get<size_t>() == 4 * n);
    std::vector<float> out(n);
    for (size_t k = 0; k < n; ++k) {
      const uint32_t w = u32(bin, v["byteOffset"].get<size_t>() + 4 * k);
      std::memcpy(&out[k], &w, 4);
    }
    return out;
  }
};

Glb parse(const std::string& bytes) {
  REQUIRE(bytes.size() >= 28);
  REQUIRE(bytes.compare(0, 4, "glTF") == 0);
  REQUIRE(u32(bytes, 4) == 2);
  REQUIRE(u32(bytes, 8) == bytes.size());
  const uint32_t jlen = u32(bytes, 12);
  REQUIRE(bytes.compare(16, 4, "JSON") == 0);
  REQUIRE(jlen % 4 == 0);
  Glb g;
  g.doc = nlohmann::json::parse(bytes.substr(20, jlen));
  const size_t b = 20 + jlen;
  const uint32_t blen = u32(bytes, b);
  REQUIRE(blen % 4 == 0);
  REQUIRE(bytes.compare(b + 4, 4, std::string("BIN\0", 4)) == 0);
  REQUIRE(b + 8 + blen == bytes.size());
  g.bin = bytes.substr(b + 8, blen);
  REQUIRE(g.doc["buffers"][0]["byteLength"].get<size_t>() == blen);
  return g;
}

/// A bent strip: 2 x 4 vertices, frame k rotates the far end by k * 0.1 rad about x.
void strip(int frames, Eigen::MatrixXi& F, std::vector<Eigen::MatrixXd>& V) {
  F.resize(6, 3);
  F << 0, 1, 2, 1, 3, 2, 2, 3, 4, 3, 5, 4, 4, 5, 6, 5, 7, 6;
  for (int k = 0; k < frames; ++k) {
    Eigen::MatrixXd X(8, 3);
    for (int i = 0; i < 8; ++i) {
      const double t = (i / 2) / 3.0, a = k * 0.1 * t;
      X.row(i) << (i % 2) * 1.0 / 3.0, t * std::cos(a) + 1e-3 * k, t * std::sin(a);
    }
    V.push_back(X);
  }
}

}  // namespace

TEST_CASE("glb sequence: base + morph target k is frame k to float precision; normals are vertex_normals") {
  Eigen::MatrixXi F;
  std::vector<Eigen::MatrixXd> V;
  strip(5, F, V);
  const std::vector<int> numbers = {11, 12, 13, 15, 19};
  const Glb g = parse(format_glb_sequence(F, V, numbers, 24.0));
  const auto& prim = g.doc["meshes"][0]["primitives"][0];
  REQUIRE(prim["targets"].size() == 4);
  const std::vector<float> base = g.floats(prim["attributes"]["POSITION"].get<int>());
  const std::vector<float> n0 = g.floats(prim["attributes"]["NORMAL"].get<int>());
  const Eigen::MatrixXd N0 = vertex_normals(V[0], F);
  for (int i = 0; i < 8; ++i)
    for (int c = 0; c < 3; ++c) {
      CHECK(base[3 * i + c] == static_cast<float>(V[0](i, c)));
      CHECK(n0[3 * i + c] == static_cast<float>(N0(i, c)));
    }
  for (int k = 1; k < 5; ++k) {
    const int acc = prim["targets"][k - 1]["POSITION"].get<int>();
    const std::vector<float> d = g.floats(acc);
    const auto& a = g.doc["accessors"][acc];
    for (int i = 0; i < 8; ++i)
      for (int c = 0; c < 3; ++c) {
        CHECK(std::abs((base[3 * i + c] + d[3 * i + c]) - V[k](i, c)) <= 2e-7);
        CHECK(d[3 * i + c] >= a["min"][c].get<double>());  // min/max bound the data...
        CHECK(d[3 * i + c] <= a["max"][c].get<double>());
      }
    for (int c = 0; c < 3; ++c) {  // ...and are attained
      bool lo = false, hi = false;
      for (int i = 0; i < 8; ++i) {
        lo |= d[3 * i + c] == a["min"][c].get<double>();
        hi |= d[3 * i + c] == a["max"][c].get<double>();
      }
      CHECK((lo && hi));
    }
  }
  CHECK(g.doc["meshes"][0]["extras"]["targetNames"][3] == "frame 0019");
}

TEST_CASE("glb sequence: one key per frame at (n - first) / fps with one-hot LINEAR weights") {
  Eigen::MatrixXi F;
  std::vector<Eigen::MatrixXd> V;
  strip(4, F, V);
  const Glb g = parse(format_glb_sequence(F, V, {1, 2, 4, 7}, 30.0));
  const auto& s = g.doc["animations"][0]["samplers"][0];
  CHECK(s["interpolation"] == "LINEAR");
  CHECK(g.doc["animations"][0]["channels"][0]["target"]["path"] == "weights");
  const std::vector<float> t = g.floats(s["input"].get<int>());
  const std::vector<float> w = g.floats(s["output"].get<int>());
  REQUIRE(t.size() == 4);
  CHECK(t == std::vector<float>{0.0f, 1.0f / 30, 3.0f / 30, 6.0f / 30});
  REQUIRE(w.size() == 4 * 3);
  for (int key = 0; key < 4; ++key)
    for (int target = 0; target < 3; ++target) CHECK(w[key * 3 + target] == (key == target + 1 ? 1.0f : 0.0f));
  CHECK(g.doc["accessors"][s["input"].get<int>()]["max"][0].get<double>() == static_cast<double>(6.0f / 30));
}

TEST_CASE("glb sequence: deterministic bytes; UV flipped to glTF's convention; one frame has no animation") {
  Eigen::MatrixXi F;
  std::vector<Eigen::MatrixXd> V;
  strip(3, F, V);
  Eigen::MatrixXd UV(8, 2);
  for (int i = 0; i < 8; ++i) UV.row(i) << (i % 2), (i / 2) / 4.0;
  const std::string a = format_glb_sequence(F, V, {1, 2, 3}, 24.0, &UV);
  CHECK(a == format_glb_sequence(F, V, {1, 2, 3}, 24.0, &UV));
  const Glb g = parse(a);
  const std::vector<float> st = g.floats(g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"].get<int>());
  for (int i = 0; i < 8; ++i) {
    CHECK(st[2 * i] == static_cast<float>(UV(i, 0)));
    CHECK(st[2 * i + 1] == static_cast<float>(1.0 - UV(i, 1)));
  }
  const Glb one = parse(format_glb_sequence(F, {V[0]}, {5}, 24.0));
  CHECK(!one.doc.contains("animations"));
  CHECK(!one.doc["meshes"][0]["primitives"][0].contains("targets"));
}

TEST_CASE("glb sequence: frames of another topology, NaN, or out-of-order frames are refused") {
  Eigen::MatrixXi F;
  std::vector<Eigen::MatrixXd> V;
  strip(3, F, V);
  std::vector<Eigen::MatrixXd> bad = V;
  bad[2].conservativeResize(7, 3);
  CHECK_THROWS_WITH(format_glb_sequence(F, bad, {1, 2, 3}, 24.0), Catch::Contains("same topology"));
  bad = V;
  bad[1](0, 0) = std::nan("");
  CHECK_THROWS_AS(format_glb_sequence(F, bad, {1, 2, 3}, 24.0), RuntimeFailure);
  CHECK_THROWS_AS(format_glb_sequence(F, V, {1, 3, 2}, 24.0), RuntimeFailure);
  CHECK_THROWS_AS(format_glb_sequence(F, V, {1, 2, 3}, 0.0), RuntimeFailure);
}
