#include "mesh/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/openmesh_reader.hpp"
#include "mesh/ply_reader.hpp"
#include "mesh/text_scan.hpp"

namespace deform {

namespace {

/// Vertices and polygon faces as read, before fan triangulation.
struct RawMesh {
  std::vector<double> xyz;
  std::vector<int> tri;  // fan-triangulated corners, 3 per triangle
  long polygons = 0;
};

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string at(long line) { return "line " + std::to_string(line) + ": "; }

void add_polygon(RawMesh& m, const std::vector<int>& poly) {
  // fan (0, i, i+1): keeps the polygon's orientation
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    m.tri.push_back(poly[0]);
    m.tri.push_back(poly[i]);
    m.tri.push_back(poly[i + 1]);
  }
  ++m.polygons;
}

double read_coordinate(TextScan& sc, const std::string& path, long line, long vertex, int k) {
  const std::string_view tok = sc.line_token();
  if (tok.empty() || tok[0] == '#')
    throw InputError(path, at(line) + "vertex " + std::to_string(vertex) + " has " + std::to_string(k) +
                               " coordinates, 3 needed (truncated file?)");
  double v;
  if (!parse_double(tok, v))
    throw InputError(path, at(line) + "vertex " + std::to_string(vertex) + " coordinate " + quote_token(tok) +
                               " is not a number");
  return v;  // NaN/inf are reported by check_mesh with the vertex index
}

RawMesh parse_obj(const std::string& path, const std::string& bytes) {
  RawMesh m;
  m.xyz.reserve(bytes.size() / 12);
  m.tri.reserve(bytes.size() / 8);
  TextScan sc(bytes);
  std::vector<int> poly;
  struct ForwardRef {
    long line, face, index;
  };
  std::vector<ForwardRef> forward;  // references to vertices not yet defined, resolved at the end
  while (!sc.at_end()) {
    const long line = sc.line();
    const std::string_view kw = sc.line_token();
    if (kw == "v") {
      const long vi = static_cast<long>(m.xyz.size() / 3);
      for (int k = 0; k < 3; ++k) m.xyz.push_back(read_coordinate(sc, path, line, vi, k));
    } else if (kw == "f") {
      poly.clear();
      const long nv = static_cast<long>(m.xyz.size() / 3);
      for (;;) {
        std::string_view tok = sc.line_token();
        if (tok.empty() || tok[0] == '#') break;
        const size_t slash = tok.find('/');
        const std::string_view idx = tok.substr(0, slash);
        long i;
        if (!parse_long(idx, i))
          throw InputError(path, at(line) + "face " + std::to_string(m.polygons) + ": index " +
                                     quote_token(tok) + " is not an integer");
        const long zero_based = i > 0 ? i - 1 : nv + i;  // negative: relative to the last vertex
        if (i == 0 || zero_based < 0)
          throw InputError(path, at(line) + "face " + std::to_string(m.polygons) + " refers to vertex " +
                                     std::to_string(i) + "; " + std::to_string(nv) +
                                     " vertices are defined before it (1-based)");
        // a vertex defined later in the file: accepted by most OBJ readers, so checked at the end
        if (zero_based >= nv) forward.push_back({line, m.polygons, i});
        poly.push_back(static_cast<int>(zero_based));
      }
      if (poly.size() < 3)
        throw InputError(path, at(line) + "face " + std::to_string(m.polygons) + " has " +
                                   std::to_string(poly.size()) +
                                   " corners, at least 3 needed (truncated file?)");
      add_polygon(m, poly);
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, comments: not geometry we use
    sc.next_line();
  }
  const long nv = static_cast<long>(m.xyz.size() / 3);
  for (const ForwardRef& r : forward)
    if (r.index > nv)
      throw InputError(path, at(r.line) + "face " + std::to_string(r.face) + " refers to vertex " +
                                 std::to_string(r.index) + "; the file has " + std::to_string(nv) +
                                 " vertices (1-based)");
  return m;
}

/// Next meaningful token of an OFF file: skips `#` comments to the end of their line.
std::string_view off_token(TextScan& sc) {
  for (;;) {
    std::string_view t = sc.token();
    if (t.empty() || t[0] != '#') return t;
    sc.next_line();
  }
}

/// Skip blanks and comment-only lines: positions the scanner on the next record's first token.
void off_next_record(TextScan& sc) {
  for (;;) {
    sc.skip_space();
    if (sc.at_end() || sc.text()[sc.pos()] != '#') return;
    sc.next_line();
  }
}

RawMesh parse_off(const std::string& path, const std::string& bytes) {
  TextScan sc(bytes);
  const std::string_view magic = off_token(sc);
  // OFF, COFF, NOFF, CNOFF, STOFF...: a prefix of optional per-vertex extras
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF" ||
      magic.find('4') != std::string_view::npos || magic.find('n') != std::string_view::npos)
    throw InputError(path, "not an OFF file (first word " + quote_token(magic) + ")");
  {
    TextScan peek = sc;
    if (peek.line_token() == "BINARY")
      throw InputError(path, "binary OFF is not supported; convert it to ASCII OFF, OBJ or PLY");
  }
  long counts[3];
  const char* names[3] = {"vertex count", "face count", "edge count"};
  for (int k = 0; k < 3; ++k) {
    const std::string_view t = off_token(sc);
    if (!parse_long(t, counts[k]) || counts[k] < 0)
      throw InputError(path, std::string("OFF header: ") + names[k] + " " + quote_token(t) +
                                 " is not a non-negative integer");
  }
  const long nv = counts[0], nf = counts[1];
  RawMesh m;
  // Reserve no more than the file can hold: a header announcing 10^12 faces in a 60-byte file threw
  // std::length_error / bad_alloc here (found by tests/fuzz); the loops below then report the
  // truncation.
  const size_t room = bytes.size();
  m.xyz.reserve(std::min<size_t>(3 * static_cast<size_t>(nv), room));
  m.tri.reserve(std::min<size_t>(3 * static_cast<size_t>(nf), room));
  for (long v = 0; v < nv; ++v) {
    off_next_record(sc);
    if (sc.at_end())
      throw InputError(path, "has " + std::to_string(v) + " vertices, the header announces " +
                                 std::to_string(nv) + " (truncated file?)");
    const long line = sc.line();
    for (int k = 0; k < 3; ++k) m.xyz.push_back(read_coordinate(sc, path, line, v, k));
    sc.next_line();  // colours, normals, texture coordinates: ignored
  }
  std::vector<int> poly;
  for (long f = 0; f < nf; ++f) {
    off_next_record(sc);
    if (sc.at_end())
      throw InputError(path, "has " + std::to_string(f) + " faces, the header announces " +
                                 std::to_string(nf) + " (truncated file?)");
    const long line = sc.line();
    const std::string_view t = sc.line_token();
    long n;
    if (!parse_long(t, n) || n < 0)
      throw InputError(path, at(line) + "face " + std::to_string(f) + ": corner count " + quote_token(t) +
                                 " is not a non-negative integer");
    poly.clear();
    for (long k = 0; k < n; ++k) {
      const std::string_view it = sc.line_token();
      long i;
      if (it.empty())
        throw InputError(path, at(line) + "face " + std::to_string(f) + " lists " + std::to_string(k) +
                                   " of its " + std::to_string(n) + " corners (truncated file?)");
      if (!parse_long(it, i))
        throw InputError(path, at(line) + "face " + std::to_string(f) + ": index " + quote_token(it) +
                                   " is not an integer");
      if (i < 0 || i >= nv)
        throw InputError(path, at(line) + "face " + std::to_string(f) + " refers to vertex " +
                                   std::to_string(i) + "; the file has " + std::to_string(nv) +
                                   " vertices (0-based)");
      poly.push_back(static_cast<int>(i));
    }
    if (n < 3)
      throw InputError(path, at(line) + "face " + std::to_string(f) + " has " + std::to_string(n) +
                                 " corners, at least 3 needed");
    add_polygon(m, poly);
    sc.next_line();  // face colours: ignored
  }
  return m;
}

/// Vertex and face counts as the file states them, for the check of OpenMesh's import.
struct FileCounts {
  long vertices = -1, faces = -1;
};

FileCounts count_ply(const std::string& path, const std::string& bytes) {
  FileCounts c;
  TextScan sc(bytes);
  if (sc.line_token() != "ply") throw InputError(path, "not a PLY file (no `ply` first line)");
  sc.next_line();
  while (!sc.at_end()) {
    const std::string_view kw = sc.line_token();
    if (kw == "end_header") return c;
    if (kw == "element") {
      const std::string_view name = sc.line_token(), n = sc.line_token();
      long v;
      if (!parse_long(n, v) || v < 0)
        throw InputError(path, "PLY header: element " + std::string(name) + " count " + quote_token(n) +
                                   " is not a non-negative integer");
      if (name == "vertex") c.vertices = v;
      if (name == "face") c.faces = v;
    }
    sc.next_line();
  }
  throw InputError(path, "PLY header has no end_header line (truncated file?)");
}

FileCounts count_obj(const std::string& bytes) {
  FileCounts c{0, 0};
  TextScan sc(bytes);
  while (!sc.at_end()) {
    const std::string_view kw = sc.line_token();
    if (kw == "v") ++c.vertices;
    if (kw == "f") ++c.faces;
    sc.next_line();
  }
  return c;
}

FileCounts count_off(const std::string& path, const std::string& bytes) {
  TextScan sc(bytes);
  off_token(sc);
  FileCounts c;
  if (!parse_long(off_token(sc), c.vertices) || !parse_long(off_token(sc), c.faces))
    throw InputError(path, "OFF header: bad vertex or face count");
  return c;
}

}  // namespace

TriMesh read_mesh(const std::string& path, const MeshReadOptions& opt) {
  const std::string ext = lower_extension(path);
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    throw InputError(path, "unknown mesh format '" + ext + "' (expected .obj, .off or .ply)");
  const std::string bytes = read_file_bytes(path);
  RawMesh raw;
  if (opt.use_openmesh || ext == ".ply") {
    const FileCounts c = !opt.use_openmesh ? FileCounts{-1, -1}
                         : ext == ".obj"   ? count_obj(bytes)
                         : ext == ".off"   ? count_off(path, bytes)
                                           : count_ply(path, bytes);
    PolygonSoup d = opt.use_openmesh ? read_with_openmesh(path, c.vertices, c.faces) : parse_ply(path, bytes);
    raw.xyz = std::move(d.xyz);
    std::vector<int> poly;
    size_t at = 0;
    for (size_t f = 0; f < d.face_sizes.size(); ++f) {
      const int n = d.face_sizes[f];
      if (n < 3)
        throw InputError(
            path, "face " + std::to_string(f) + " has " + std::to_string(n) + " corners, at least 3 needed");
      poly.assign(d.corners.begin() + at, d.corners.begin() + at + n);
      at += n;
      add_polygon(raw, poly);
    }
  } else {
    raw = ext == ".obj" ? parse_obj(path, bytes) : parse_off(path, bytes);
  }
  TriMesh mesh;
  const long nv = static_cast<long>(raw.xyz.size() / 3), nt = static_cast<long>(raw.tri.size() / 3);
  mesh.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(raw.xyz.data(), nv, 3);
  mesh.F = Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>>(raw.tri.data(), nt, 3);
  if (opt.repair) {
    MeshRepair rep = repair_mesh(mesh, opt.zero_area_rel);
    if (opt.repair_log) *opt.repair_log = std::move(rep);
  }
  if (opt.check || opt.report) {
    MeshReport report = check_mesh(mesh, opt.zero_area_rel);
    if (opt.check) throw_if_invalid(report, path);
    if (opt.report) *opt.report = std::move(report);
  }
  return mesh;
}

}  // namespace deform
