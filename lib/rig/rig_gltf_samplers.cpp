// glTF sampler modes read from the file (rig_gltf_samplers.hpp). Follows the glTF 2.0 spec, sections
// "Binary glTF Layout", "Buffers and Buffer Views", "Accessors" and "Animations".
#include "rig/rig_gltf_samplers.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <type_traits>

#include "core/error.hpp"

namespace deform {

namespace {

using nlohmann::json;
using Bytes = std::vector<unsigned char>;

Bytes read_bytes(const std::string& path, const std::string& source, const std::string& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(source, where + ": cannot read '" + path + "'");
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

uint32_t u32(const Bytes& b, size_t at) {
  return uint32_t(b[at]) | uint32_t(b[at + 1]) << 8 | uint32_t(b[at + 2]) << 16 | uint32_t(b[at + 3]) << 24;
}

/// RFC 4648 base64 (padding and whitespace tolerated); false on another character.
bool base64_decode(const std::string& text, size_t from, Bytes& out) {
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = from; i < text.size(); ++i) {
    const char c = text[i];
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    else if (c == '=' || std::isspace(static_cast<unsigned char>(c))) continue;
    else return false;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xFF));
    }
  }
  return true;
}

/// The file's JSON and, for a .glb, its BIN chunk.
struct GltfFile {
  std::string source;
  json doc;
  Bytes glb_bin;
  std::map<int, Bytes> buffers;  // loaded on demand
};

GltfFile open_gltf(const std::string& path) {
  GltfFile f;
  f.source = path;
  const Bytes b = read_bytes(path, path, "the file");
  std::string text;
  if (b.size() >= 12 && u32(b, 0) == 0x46546C67u) {  // "glTF": a binary container
    size_t at = 12;
    while (at + 8 <= b.size()) {
      const size_t len = u32(b, at), type = u32(b, at + 4);
      if (at + 8 + len > b.size()) throw InputError(path, "a .glb chunk runs past the end of the file");
      if (type == 0x4E4F534Au && text.empty()) text.assign(b.begin() + long(at + 8), b.begin() + long(at + 8 + len));
      if (type == 0x004E4942u && f.glb_bin.empty()) f.glb_bin.assign(b.begin() + long(at + 8), b.begin() + long(at + 8 + len));
      at += 8 + len;
    }
  } else {
    text.assign(b.begin(), b.end());
  }
  try {
    f.doc = json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("the glTF JSON does not parse: ") + e.what());
  }
  return f;
}

const json& member(const json& obj, const char* key, const std::string& source, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key)) throw InputError(source, where + "." + key + " is missing");
  return obj.at(key);
}

size_t index_in(const json& doc, const char* array, const json& value, const std::string& source, const std::string& where) {
  if (!value.is_number_integer() || !doc.contains(array) || !doc.at(array).is_array() || value.get<long long>() < 0 ||
      value.get<long long>() >= static_cast<long long>(doc.at(array).size()))
    throw InputError(source, where + " is not an index into " + array);
  return value.get<size_t>();
}

const Bytes& buffer(GltfFile& f, size_t i) {
  auto it = f.buffers.find(static_cast<int>(i));
  if (it != f.buffers.end()) return it->second;
  const std::string where = "buffers[" + std::to_string(i) + "]";
  const json& b = f.doc.at("buffers").at(i);
  Bytes data;
  if (!b.contains("uri")) {
    if (i != 0 || f.glb_bin.empty()) throw InputError(f.source, where + " has no uri and the file no BIN chunk");
    data = f.glb_bin;
  } else {
    const std::string uri = b.at("uri").get<std::string>();
    const size_t comma = uri.find(";base64,");
    if (uri.rfind("data:", 0) == 0) {
      if (comma == std::string::npos || !base64_decode(uri, comma + 8, data))
        throw InputError(f.source, where + ".uri is a data: URI that is not valid base64");
    } else {
      const auto dir = std::filesystem::path(f.source).parent_path();
      data = read_bytes((dir / uri).string(), f.source, where + ".uri");  // as assimp: no %-decoding
    }
  }
  return f.buffers.emplace(static_cast<int>(i), std::move(data)).first->second;
}

/// One accessor as doubles, `components` per element (float, or normalised integers).
std::vector<double> read_accessor(GltfFile& f, const json& index, int components, const std::string& where) {
  const size_t a = index_in(f.doc, "accessors", index, f.source, where);
  const std::string aw = "accessors[" + std::to_string(a) + "]";
  const json& acc = f.doc.at("accessors").at(a);
  if (acc.contains("sparse")) throw InputError(f.source, aw + " is sparse, which sampler reading does not support");
  const int type = member(acc, "componentType", f.source, aw).get<int>();
  const std::string shape = member(acc, "type", f.source, aw).get<std::string>();
  const bool norm = acc.value("normalized", false);
  const std::map<int, int> sizes = {{5126, 4}, {5120, 1}, {5121, 1}, {5122, 2}, {5123, 2}};
  if (!sizes.count(type) || (type != 5126 && !norm))
    throw InputError(f.source, aw + ".componentType " + std::to_string(type) + " is not float or normalised 8/16-bit");
  const char* want = components == 1 ? "SCALAR" : components == 3 ? "VEC3" : "VEC4";
  if (shape != want) throw InputError(f.source, aw + ".type is " + shape + ", expected " + want);
  const size_t count = member(acc, "count", f.source, aw).get<size_t>(), cs = static_cast<size_t>(sizes.at(type));
  const size_t v = index_in(f.doc, "bufferViews", member(acc, "bufferView", f.source, aw), f.source, aw + ".bufferView");
  const json& view = f.doc.at("bufferViews").at(v);
  const std::string vw = "bufferViews[" + std::to_string(v) + "]";
  const Bytes& buf = buffer(f, index_in(f.doc, "buffers", member(view, "buffer", f.source, vw), f.source, vw + ".buffer"));
  const size_t elem = cs * static_cast<size_t>(components), stride = view.value("byteStride", size_t(0)) ? view.value("byteStride", size_t(0)) : elem;
  const size_t vstart = view.value("byteOffset", size_t(0)), vlen = member(view, "byteLength", f.source, vw).get<size_t>();
  const size_t start = acc.value("byteOffset", size_t(0));
  if (count > 0 && (vstart + vlen > buf.size() || start + (count - 1) * stride + elem > vlen))
    throw InputError(f.source, aw + " reaches past the end of " + vw + " or its buffer");
  std::vector<double> out(count * static_cast<size_t>(components));
  for (size_t e = 0; e < count; ++e)
    for (size_t c = 0; c < static_cast<size_t>(components); ++c) {
      const unsigned char* p = buf.data() + vstart + start + e * stride + c * cs;
      double x;
      if (type == 5126) { float g; std::memcpy(&g, p, 4); x = g; }
      else if (type == 5120) x = std::max(static_cast<int8_t>(*p) / 127.0, -1.0);
      else if (type == 5121) x = *p / 255.0;
      else if (type == 5122) { int16_t h; std::memcpy(&h, p, 2); x = std::max(h / 32767.0, -1.0); }
      else { uint16_t h; std::memcpy(&h, p, 2); x = h / 65535.0; }
      out[e * static_cast<size_t>(components) + c] = x;
    }
  return out;
}

/// assimp's name of node n (glTF2Importer GetNodeName: the name, else the id, which assimp 5.2.5 makes "nodes[<n>]").
std::string node_name(const json& doc, size_t n) {
  const json& node = doc.at("nodes").at(n);
  const std::string name = node.is_object() && node.contains("name") && node.at("name").is_string() ? node.at("name").get<std::string>() : "";
  return name.empty() ? "nodes[" + std::to_string(n) + "]" : name;
}

GltfModeChannel read_channel(GltfFile& f, size_t a, size_t c) {
  const json& anim = f.doc.at("animations").at(a);
  const std::string cw = "animations[" + std::to_string(a) + "].channels[" + std::to_string(c) + "]";
  const json& ch = anim.at("channels").at(c);
  GltfModeChannel out;
  out.animation = static_cast<int>(a);
  const json& target = member(ch, "target", f.source, cw);
  out.path = member(target, "path", f.source, cw + ".target").get<std::string>();
  out.node_name = node_name(f.doc, index_in(f.doc, "nodes", member(target, "node", f.source, cw + ".target"), f.source, cw + ".target.node"));
  const json& s = member(ch, "sampler", f.source, cw);
  if (!s.is_number_integer() || s.get<long long>() < 0 || !anim.contains("samplers") || s.get<size_t>() >= anim.at("samplers").size())
    throw InputError(f.source, cw + ".sampler is not an index into the animation's samplers");
  out.where = "animations[" + std::to_string(a) + "].samplers[" + std::to_string(s.get<size_t>()) + "]";
  const json& sampler = anim.at("samplers").at(s.get<size_t>());
  const std::string mode = sampler.value("interpolation", std::string("LINEAR"));
  out.mode = mode == "CUBICSPLINE" ? KeyInterpolation::kSmooth : mode == "STEP" ? KeyInterpolation::kStep : KeyInterpolation::kLinear;
  // LINEAR: assimp's keys are the file's, not read again; morph weights are not a rig's business.
  if (out.mode == KeyInterpolation::kLinear || (out.path != "translation" && out.path != "rotation" && out.path != "scale"))
    return out.mode = KeyInterpolation::kLinear, out;
  out.components = out.path == "rotation" ? 4 : 3;
  const std::vector<double> t = read_accessor(f, member(sampler, "input", f.source, out.where), 1, out.where + ".input");
  for (double x : t) out.input.push_back(static_cast<float>(x));
  out.output = read_accessor(f, member(sampler, "output", f.source, out.where), out.components, out.where + ".output");
  const size_t per = out.mode == KeyInterpolation::kSmooth ? 3 : 1;
  if (out.output.size() != t.size() * per * static_cast<size_t>(out.components))
    throw InputError(f.source, out.where + ": output has " + std::to_string(out.output.size() / static_cast<size_t>(out.components)) +
                                   " elements for " + std::to_string(t.size()) + " key times (" + mode + " needs " +
                                   std::to_string(per) + " a key)");
  return out;
}

}  // namespace

bool is_gltf_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".gltf" || ext == ".glb";
}

std::vector<GltfModeChannel> read_gltf_mode_channels(const std::string& path) {
  GltfFile f = open_gltf(path);
  std::vector<GltfModeChannel> out;
  if (!f.doc.is_object() || !f.doc.contains("animations") || !f.doc.at("animations").is_array()) return out;
  const json& anims = f.doc.at("animations");
  try {
    for (size_t a = 0; a < anims.size(); ++a) {
      if (!anims.at(a).is_object() || !anims.at(a).contains("channels") || !anims.at(a).at("channels").is_array()) continue;
      for (size_t c = 0; c < anims.at(a).at("channels").size(); ++c) {
        GltfModeChannel ch = read_channel(f, a, c);
        if (ch.mode != KeyInterpolation::kLinear) out.push_back(std::move(ch));
      }
    }
  } catch (const json::exception& e) {  // a member of the wrong JSON type
    throw InputError(path, std::string("the glTF animations do not have the spec's shape: ") + e.what());
  }
  return out;
}

namespace {

/// Keys of one component from a sampler: times as assimp's glTF importer makes them (float seconds
/// times 1000.f, in float); STEP values, or CUBICSPLINE (in, value, out) triples with the tangents
/// per tick. A key at its predecessor's time replaces it, as import_animations does.
template <class Keys, class Tangent>
void sampler_keys(const GltfModeChannel& ch, Keys& keys, const std::string& source) {
  const size_t c = static_cast<size_t>(ch.components), per = ch.mode == KeyInterpolation::kSmooth ? 3 : 1;
  Keys out;
  out.mode = ch.mode;
  for (size_t k = 0; k < ch.input.size(); ++k) {
    const double t = static_cast<double>(ch.input[k] * 1000.f);
    Eigen::Matrix<double, Eigen::Dynamic, 1> v[3];
    for (size_t j = 0; j < per; ++j) v[j] = Eigen::Map<const Eigen::VectorXd>(ch.output.data() + (k * per + j) * c, static_cast<long>(c));
    if (!std::isfinite(t) || !v[0].allFinite() || (per == 3 && (!v[1].allFinite() || !v[2].allFinite())))
      throw InputError(source, ch.where + ": key " + std::to_string(k) + " is not finite");
    if (!out.time.empty() && t < out.time.back()) throw InputError(source, ch.where + ".input: key times go backwards");
    if (out.time.empty() || t > out.time.back()) {
      out.time.push_back(t);
      out.value.emplace_back();
      if (per == 3) out.in_tangent.emplace_back(), out.out_tangent.emplace_back();
    }
    const Eigen::VectorXd value = per == 3 ? v[1] : v[0];
    if constexpr (std::is_same<Tangent, Eigen::Vector4d>::value) {
      if (!(value.norm() > 1e-12)) throw InputError(source, ch.where + ": key " + std::to_string(k) + " is not a rotation");
      // glTF stores x y z w; the spline runs on these raw components, the step keys are normalised
      const Eigen::Quaterniond q(value(3), value(0), value(1), value(2));
      out.value.back() = per == 3 ? q : q.normalized();
    } else {
      out.value.back() = value;
    }
    if (per == 3) out.in_tangent.back() = Tangent(v[0] / 1000.0), out.out_tangent.back() = Tangent(v[2] / 1000.0);
  }
  keys = std::move(out);
}

}  // namespace

void apply_gltf_mode_channels(const std::vector<GltfModeChannel>& channels, const RigNodes& nodes,
                              std::vector<RigAnimation>& animations, std::vector<std::string>& warnings,
                              const std::string& source) {
  for (const GltfModeChannel& ch : channels) {
    const int node = find_node(nodes, ch.node_name);
    RigChannel* target = nullptr;
    if (ch.animation >= 0 && ch.animation < static_cast<int>(animations.size()))
      for (RigChannel& rc : animations[static_cast<size_t>(ch.animation)].channels)
        if (node >= 0 && rc.node == node) target = &rc;
    if (!target) {
      warnings.push_back(ch.where + " (" + ch.path + " of node '" + ch.node_name +
                         "') matches no imported channel; its interpolation mode is ignored");
      continue;
    }
    if (ch.path == "rotation") sampler_keys<RigQuatKeys, Eigen::Vector4d>(ch, target->rotation, source);
    else if (ch.path == "translation") sampler_keys<RigVectorKeys, Eigen::Vector3d>(ch, target->position, source);
    else sampler_keys<RigVectorKeys, Eigen::Vector3d>(ch, target->scaling, source);
  }
}

}  // namespace deform
