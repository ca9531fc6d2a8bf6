#include "mesh/ply_reader.hpp"

#include <cstdint>
#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "mesh/text_scan.hpp"

namespace deform {

namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool type_of(std::string_view s, Type& t) {
  struct {
    const char* a;
    const char* b;
    Type t;
  } names[] = {{"char", "int8", Type::i8},      {"uchar", "uint8", Type::u8},
               {"short", "int16", Type::i16},   {"ushort", "uint16", Type::u16},
               {"int", "int32", Type::i32},     {"uint", "uint32", Type::u32},
               {"float", "float32", Type::f32}, {"double", "float64", Type::f64}};
  for (const auto& n : names)
    if (s == n.a || s == n.b) {
      t = n.t;
      return true;
    }
  return false;
}

size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    default:
      return 8;
  }
}

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::u8, type = Type::f32;
};

struct Element {
  std::string name;
  long count = 0;
  std::vector<Property> props;
};

/// Reads values from the body in the file's encoding.
class Body {
 public:
  Body(const std::string& path, const std::string& bytes, size_t begin, int format)
      : path_(path), b_(bytes), pos_(begin), format_(format), scan_(bytes) {
    scan_.set_pos(begin);
  }
  double value(Type t, const char* what) {
    if (format_ == 0) {
      const std::string_view tok = scan_.token();
      double v;
      if (tok.empty())
        throw InputError(path_, std::string("PLY body ends inside ") + what + " (truncated file?)");
      if (!parse_double(tok, v))
        throw InputError(path_, "line " + std::to_string(scan_.line()) + ": " + quote_token(tok) +
                                    " is not a number (" + what + ")");
      return v;
    }
    const size_t n = size_of(t);
    if (pos_ + n > b_.size())
      throw InputError(path_, std::string("PLY body ends inside ") + what + " (truncated file?)");
    unsigned char raw[8];
    std::memcpy(raw, b_.data() + pos_, n);
    pos_ += n;
    if (format_ != host_order()) {
      for (size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    }
    switch (t) {
      case Type::i8: {
        int8_t v;
        std::memcpy(&v, raw, 1);
        return v;
      }
      case Type::u8: {
        uint8_t v;
        std::memcpy(&v, raw, 1);
        return v;
      }
      case Type::i16: {
        int16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::u16: {
        uint16_t v;
        std::memcpy(&v, raw, 2);
        return v;
      }
      case Type::i32: {
        int32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::u32: {
        uint32_t v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      case Type::f32: {
        float v;
        std::memcpy(&v, raw, 4);
        return v;
      }
      default: {
        double v;
        std::memcpy(&v, raw, 8);
        return v;
      }
    }
  }

 private:
  static int host_order() {
    const uint16_t probe = 1;
    return *reinterpret_cast<const unsigned char*>(&probe) == 1 ? 1 : 2;
  }
  const std::string& path_;
  const std::string& b_;
  size_t pos_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  TextScan scan_;
};

/// The header: the body's encoding and its elements in file order.
struct PlyHeader {
  int format = -1;  // 0 ascii, 1 little endian, 2 big endian
  std::vector<Element> elements;
  size_t body = 0;  // offset of the first byte after end_header's line
};

/// A `property [list count_type] type name` line, after its keyword.
Property property_line(const std::string& path, TextScan& sc, long line) {
  Property p;
  std::string_view t = sc.line_token();
  if (t == "list") {
    p.list = true;
    const std::string_view ct = sc.line_token();
    if (!type_of(ct, p.count_type))
      throw InputError(path, "line " + std::to_string(line) + ": unknown PLY type " + quote_token(ct));
    t = sc.line_token();
  }
  if (!type_of(t, p.type))
    throw InputError(path, "line " + std::to_string(line) + ": unknown PLY type " + quote_token(t));
  p.name = std::string(sc.line_token());
  return p;
}

PlyHeader parse_header(const std::string& path, const std::string& bytes) {
  TextScan sc(bytes);
  if (sc.line_token() != "ply") throw InputError(path, "not a PLY file (no `ply` first line)");
  sc.next_line();
  PlyHeader h;
  bool ended = false;
  while (!sc.at_end() && !ended) {
    const long line = sc.line();
    const std::string_view kw = sc.line_token();
    if (kw == "format") {
      const std::string_view f = sc.line_token();
      h.format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -1;
      if (h.format < 0)
        throw InputError(path, "line " + std::to_string(line) + ": unknown PLY format " + quote_token(f));
    } else if (kw == "element") {
      Element e;
      e.name = std::string(sc.line_token());
      const std::string_view n = sc.line_token();
      if (!parse_long(n, e.count) || e.count < 0)
        throw InputError(path, "line " + std::to_string(line) + ": element " + e.name + " count " +
                                   quote_token(n) + " is not a non-negative integer");
      h.elements.push_back(e);
    } else if (kw == "property") {
      if (h.elements.empty()) throw InputError(path, "line " + std::to_string(line) + ": property before any element");
      h.elements.back().props.push_back(property_line(path, sc, line));
    } else if (kw == "end_header") {
      ended = true;
    }
    sc.next_line();  // comment, obj_info
  }
  if (!ended) throw InputError(path, "PLY header has no end_header line (truncated file?)");
  if (h.format < 0) throw InputError(path, "PLY header has no format line");
  h.body = sc.pos();
  return h;
}

/// What an element's properties feed: x, y, z of `vertex`, the index list of `face` (-1: none).
struct ElementRoles {
  bool is_vertex = false, is_face = false;
  int xyz_of[3] = {-1, -1, -1};
  int list_of = -1;
};

/// The roles of e's properties, refusing a vertex element without x, y, z and a face element
/// without its list or before the vertices (nv < 0: no vertex element yet).
ElementRoles roles_of(const std::string& path, const Element& e, long nv) {
  ElementRoles r;
  r.is_vertex = e.name == "vertex";
  r.is_face = e.name == "face";
  for (size_t i = 0; i < e.props.size(); ++i) {
    const Property& p = e.props[i];
    if (r.is_vertex && !p.list && (p.name == "x" || p.name == "y" || p.name == "z")) r.xyz_of[p.name[0] - 'x'] = int(i);
    if (r.is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) r.list_of = int(i);
  }
  if (r.is_vertex && (r.xyz_of[0] < 0 || r.xyz_of[1] < 0 || r.xyz_of[2] < 0))
    throw InputError(path, "PLY element vertex lacks one of the properties x, y, z");
  if (r.is_face && r.list_of < 0) throw InputError(path, "PLY element face has no list property vertex_indices");
  if (r.is_face && nv < 0) throw InputError(path, "PLY element face comes before element vertex");
  return r;
}

/// One list property of item `item` of e (property i); a face's index list goes into d.
void read_list(const std::string& path, size_t file_size, const Element& e, const ElementRoles& roles, size_t i,
               long item, long nv, Body& body, PolygonSoup& d) {
  const Property& p = e.props[i];
  const double cnt = body.value(p.count_type, roles.is_face ? "a face" : "a list");
  if (!(cnt >= 0))
    throw InputError(path, "PLY list of " + e.name + " " + std::to_string(item) + " has a negative length");
  // Each entry takes at least one byte, so a length beyond the file's size is corrupt; checked
  // before the cast to long, which overflows for a float length such as 1e30 (found by tests/fuzz).
  if (cnt > static_cast<double>(file_size) || cnt != std::floor(cnt))
    throw InputError(path, "PLY list of " + e.name + " " + std::to_string(item) + " has length " + std::to_string(cnt) +
                               ", not a whole number the file's " + std::to_string(file_size) +
                               " bytes can hold (corrupt file?)");
  const long n = static_cast<long>(cnt);
  const bool indices = roles.is_face && int(i) == roles.list_of;
  for (long k = 0; k < n; ++k) {
    const double v = body.value(p.type, roles.is_face ? "a face" : "a list");
    if (indices) {
      if (!(v >= 0 && v < nv) || v != static_cast<double>(static_cast<long>(v)))
        throw InputError(path, "face " + std::to_string(item) + " refers to vertex " + std::to_string(v) +
                                   "; the file has " + std::to_string(nv) + " vertices (0-based)");
      d.corners.push_back(static_cast<int>(v));
    }
  }
  if (indices) d.face_sizes.push_back(static_cast<int>(n));
}

/// Every item of e, read in the file's order; vertex coordinates and face lists go into d.
void read_items(const std::string& path, size_t file_size, const Element& e, const ElementRoles& roles, long nv,
                Body& body, PolygonSoup& d) {
  for (long item = 0; item < e.count; ++item)
    for (size_t i = 0; i < e.props.size(); ++i) {
      const Property& p = e.props[i];
      if (p.list) {
        read_list(path, file_size, e, roles, i, item, nv, body, d);
        continue;
      }
      const double v = body.value(p.type, roles.is_vertex ? "a vertex" : "an element");
      if (roles.is_vertex)
        for (int k = 0; k < 3; ++k)
          if (roles.xyz_of[k] == int(i)) d.xyz[3 * item + k] = v;
    }
}

}  // namespace

PolygonSoup parse_ply(const std::string& path, const std::string& bytes) {
  const PlyHeader h = parse_header(path, bytes);
  PolygonSoup d;
  Body body(path, bytes, h.body, h.format);
  long nv = -1;
  for (const Element& e : h.elements) {
    const ElementRoles roles = roles_of(path, e, nv);
    if (roles.is_vertex) {
      // Every vertex takes at least one byte per coordinate: a larger count is a corrupt header (it
      // made a huge allocation before reading anything; found by tests/fuzz).
      if (e.count > static_cast<long>((bytes.size() - h.body) / 3))
        throw InputError(path, "PLY element vertex count " + std::to_string(e.count) + " exceeds what the file's " +
                                   std::to_string(bytes.size()) + " bytes can hold (truncated or corrupt header?)");
      nv = e.count;
      d.xyz.resize(3 * e.count);
    }
    // Any element's item takes at least one byte per property, and one without properties reads
    // nothing: an unknown element of 1e13 empty items spun for hours (found by tests/fuzz).
    if (e.props.empty()) continue;
    if (e.count > static_cast<long>(bytes.size()))
      throw InputError(path, "PLY element " + e.name + " count " + std::to_string(e.count) + " exceeds what the file's " +
                                 std::to_string(bytes.size()) + " bytes can hold (truncated or corrupt header?)");
    read_items(path, bytes.size(), e, roles, nv, body, d);
  }
  if (nv < 0) throw InputError(path, "PLY file has no element vertex");
  return d;
}

}  // namespace deform
