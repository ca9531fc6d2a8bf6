#include "gltf/glb_sequence.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/vertex_normals.hpp"

namespace deform {
namespace {

constexpr int kUnsignedInt = 5125, kFloat = 5126;             // accessor componentType
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;  // bufferView target

/// Append a 32-bit value little-endian (glTF's byte order, whatever the host's).
template <typename T>
void put_le(std::string& bin, T value) {
  static_assert(sizeof(T) == 4, "glTF components here are 32-bit");
  uint32_t u;
  std::memcpy(&u, &value, 4);
  const char b[4] = {static_cast<char>(u & 0xff), static_cast<char>((u >> 8) & 0xff),
                     static_cast<char>((u >> 16) & 0xff), static_cast<char>((u >> 24) & 0xff)};
  bin.append(b, 4);
}

/// The JSON and binary chunk under construction: one bufferView per accessor, in the order they
/// are added, each starting at a multiple of 4 (every component here is 4 bytes).
class GlbBuilder {
 public:
  nlohmann::json accessors = nlohmann::json::array(), views = nlohmann::json::array();
  std::string bin;

  /// A float accessor of `m`'s rows (VEC2/VEC3 by its columns, SCALAR for one column), with min/max
  /// when asked (glTF requires them for POSITION and animation inputs). @return its index
  int add_floats(const Eigen::MatrixXf& m, int target, bool bounds) {
    const size_t at = bin.size();
    put_rows(m);
    nlohmann::json a = {{"bufferView", add_view(at, target)}, {"componentType", kFloat}, {"count", m.rows()},
                        {"type", m.cols() == 1 ? "SCALAR" : "VEC" + std::to_string(m.cols())}};
    if (bounds && m.rows() > 0) {
      // The written floats' own extremes, exactly (float -> double is exact).
      std::vector<double> lo, hi;
      for (Eigen::Index k = 0; k < m.cols(); ++k) {
        lo.push_back(static_cast<double>(m.col(k).minCoeff()) + 0.0);
        hi.push_back(static_cast<double>(m.col(k).maxCoeff()) + 0.0);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    accessors.push_back(std::move(a));
    return static_cast<int>(accessors.size()) - 1;
  }

  /// The triangle indices as UNSIGNED_INT scalars. @return the accessor's index
  int add_indices(const Eigen::MatrixXi& F) {
    const size_t at = bin.size();
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) put_le(bin, static_cast<uint32_t>(F(f, k)));
    accessors.push_back({{"bufferView", add_view(at, kElementArrayBuffer)}, {"componentType", kUnsignedInt},
                         {"count", F.rows() * 3}, {"type", "SCALAR"}});
    return static_cast<int>(accessors.size()) - 1;
  }

 private:
  /// `m` row after row (glTF's interleaving of a VECn accessor), -0 written as 0; one resize and a
  /// copy per value (appending 4 bytes at a time cost more than the rest of the file).
  void put_rows(const Eigen::MatrixXf& m) {
    const size_t at = bin.size();
    bin.resize(at + 4 * static_cast<size_t>(m.size()));
    char* p = bin.data() + at;
    const uint16_t probe = 1;
    const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index k = 0; k < m.cols(); ++k, p += 4) {
        const float v = m(i, k) == 0 ? 0.0f : m(i, k);
        uint32_t u;
        std::memcpy(&u, &v, 4);
        if (!little) u = (u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24);
        std::memcpy(p, &u, 4);
      }
  }

  int add_view(size_t at, int target) {
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", at}, {"byteLength", bin.size() - at}};
    if (target != 0) v["target"] = target;
    views.push_back(std::move(v));
    return static_cast<int>(views.size()) - 1;
  }
};

void check_sequence(const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                    const std::vector<int>& numbers, double fps, const Eigen::MatrixXd* UV) {
  if (frames.empty()) throw RuntimeFailure("glTF sequence: no frame to write");
  if (numbers.size() != frames.size())
    throw InternalError("format_glb_sequence", std::to_string(frames.size()) + " frames but " +
                                                   std::to_string(numbers.size()) + " frame numbers");
  if (!(fps > 0)) throw RuntimeFailure("glTF sequence: frames per second must be > 0");
  const Eigen::Index nv = frames[0].rows();
  for (size_t k = 0; k < frames.size(); ++k) {
    const std::string which = "glTF sequence: frame " + std::to_string(numbers[k]);
    if (frames[k].rows() != nv || frames[k].cols() != 3)
      throw RuntimeFailure(which + " has " + std::to_string(frames[k].rows()) + " vertices, frame " +
                           std::to_string(numbers[0]) + " " + std::to_string(nv) +
                           ": every frame of a sequence must have the same topology");
    if (!frames[k].allFinite()) throw RuntimeFailure(which + " holds NaN or inf");
    if (k > 0 && numbers[k] <= numbers[k - 1]) throw RuntimeFailure(which + " does not follow the frame before it");
  }
  if (F.cols() != 3 && F.rows() > 0) throw RuntimeFailure("glTF sequence: faces must be #F by 3");
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= nv))
    throw RuntimeFailure("glTF sequence: a face refers to a vertex out of range");
  if (UV && (UV->rows() != nv || UV->cols() != 2 || !UV->allFinite()))
    throw RuntimeFailure("glTF sequence: texture coordinates must be #V by 2 and finite");
  // Positions and normals of every frame plus the one-hot weights (N^2): glTF lengths are 32-bit.
  const double n = static_cast<double>(frames.size());
  const double bytes = 24.0 * n * static_cast<double>(nv) + 12.0 * static_cast<double>(F.rows()) + 4.0 * n * n;
  if (bytes > 4.0e9)
    throw RuntimeFailure("glTF sequence: " + std::to_string(frames.size()) + " frames of " + std::to_string(nv) +
                         " vertices pass glTF's 4 GiB limit of one .glb; write fewer frames per file (--frames)");
}

}  // namespace

namespace {

/// The animation of the morph weights: one key per frame, one-hot weights. @return the animation
nlohmann::json weight_animation(GlbBuilder& b, const std::vector<int>& numbers, double fps) {
  const Eigen::Index n = static_cast<Eigen::Index>(numbers.size());
  Eigen::MatrixXf times(n, 1);
  for (Eigen::Index k = 0; k < n; ++k) times(k, 0) = static_cast<float>((numbers[k] - numbers[0]) / fps);
  // Key k's n - 1 weights, keys one after the other (glTF's layout of a weights sampler output).
  Eigen::MatrixXf weights = Eigen::MatrixXf::Zero(n * (n - 1), 1);
  for (Eigen::Index k = 1; k < n; ++k) weights(k * (n - 1) + (k - 1), 0) = 1.0f;
  const int input = b.add_floats(times, 0, true);
  const int output = b.add_floats(weights, 0, false);
  nlohmann::json sampler = {{"input", input}, {"output", output}, {"interpolation", "LINEAR"}};
  nlohmann::json channel = {{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}};
  return {{"name", "sequence"},
          {"samplers", nlohmann::json::array({sampler})},
          {"channels", nlohmann::json::array({channel})},
          {"extras", {{"fps", fps}, {"frames", numbers}}}};
}

/// The glTF container: 12-byte header, the JSON chunk (space-padded to 4 bytes), the BIN chunk
/// (zero-padded).
std::string glb_container(const nlohmann::json& doc, const std::string& bin_in) {
  std::string text = doc.dump();
  while (text.size() % 4 != 0) text += ' ';
  const size_t pad = (4 - bin_in.size() % 4) % 4;
  const std::string bin_pad(pad, '\0');
  const size_t blen = bin_in.size() + pad;
  std::string out;
  out.reserve(28 + text.size() + blen);
  put_le(out, static_cast<uint32_t>(0x46546C67));  // "glTF"
  put_le(out, static_cast<uint32_t>(2));
  put_le(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + blen));
  put_le(out, static_cast<uint32_t>(text.size()));
  put_le(out, static_cast<uint32_t>(0x4E4F534A));  // "JSON"
  out += text;
  put_le(out, static_cast<uint32_t>(blen));
  put_le(out, static_cast<uint32_t>(0x004E4942));  // "BIN\0"
  out += bin_in;
  out += bin_pad;
  return out;
}

}  // namespace

std::string format_glb_sequence(const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                                const std::vector<int>& frame_numbers, double fps, const Eigen::MatrixXd* UV,
                                const std::string& generator) {
  check_sequence(F, frames, frame_numbers, fps, UV);
  GlbBuilder b;
  const size_t nv = static_cast<size_t>(frames[0].rows()), n = frames.size();
  b.bin.reserve(12 * static_cast<size_t>(F.rows()) + nv * (24 + (UV ? 8 : 0)) + (n - 1) * 24 * nv + 4 * n * n + 16);
  nlohmann::json prim = {{"mode", 4}, {"indices", b.add_indices(F)}};
  const Eigen::MatrixXd N0 = vertex_normals(frames[0], F);
  prim["attributes"]["POSITION"] = b.add_floats(frames[0].cast<float>(), kArrayBuffer, true);
  prim["attributes"]["NORMAL"] = b.add_floats(N0.cast<float>(), kArrayBuffer, false);
  if (UV) {
    Eigen::MatrixXd st = *UV;
    st.col(1) = 1.0 - st.col(1).array();
    prim["attributes"]["TEXCOORD_0"] = b.add_floats(st.cast<float>(), kArrayBuffer, false);
  }
  nlohmann::json targets = nlohmann::json::array(), names = nlohmann::json::array();
  for (size_t k = 1; k < frames.size(); ++k) {
    // Differences in double, rounded once: base + delta is the frame to float precision.
    const Eigen::MatrixXf dv = (frames[k] - frames[0]).cast<float>();
    const Eigen::MatrixXf dn = (vertex_normals(frames[k], F) - N0).cast<float>();
    targets.push_back({{"POSITION", b.add_floats(dv, kArrayBuffer, true)}, {"NORMAL", b.add_floats(dn, kArrayBuffer, false)}});
    char name[32];
    std::snprintf(name, sizeof name, "frame %04d", frame_numbers[k]);
    names.push_back(name);
  }
  nlohmann::json mesh = {{"name", "sequence"}};
  if (!targets.empty()) {
    prim["targets"] = std::move(targets);
    mesh["weights"] = std::vector<double>(frames.size() - 1, 0.0);
    mesh["extras"]["targetNames"] = std::move(names);
  }
  mesh["primitives"] = nlohmann::json::array({std::move(prim)});
  nlohmann::json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", generator}};
  doc["scene"] = 0;
  nlohmann::json scene, node;
  scene["nodes"] = nlohmann::json::array({0});
  node["name"] = "deform";
  node["mesh"] = 0;
  doc["scenes"] = nlohmann::json::array({scene});
  doc["nodes"] = nlohmann::json::array({node});
  doc["meshes"] = nlohmann::json::array({std::move(mesh)});
  if (frames.size() > 1) doc["animations"] = nlohmann::json::array({weight_animation(b, frame_numbers, fps)});
  doc["accessors"] = std::move(b.accessors);
  doc["bufferViews"] = std::move(b.views);
  nlohmann::json buffer;
  buffer["byteLength"] = (b.bin.size() + 3) / 4 * 4;
  doc["buffers"] = nlohmann::json::array({buffer});
  return glb_container(doc, b.bin);
}

void write_glb_sequence(const std::string& path, const Eigen::MatrixXi& F, const std::vector<Eigen::MatrixXd>& frames,
                        const std::vector<int>& frame_numbers, double fps, const Eigen::MatrixXd* UV,
                        const std::string& generator) {
  write_text_atomic(path, format_glb_sequence(F, frames, frame_numbers, fps, UV, generator));
}

}  // namespace deform
