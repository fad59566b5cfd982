// PLY (G. Turk, "The PLY Polygon File Format", 1994), ASCII and binary of either byte order: the vertex
// element's x, y, z (any scalar type) and the face element's vertex_indices (or vertex_index) lists; every
// other element and property is skipped by its declared type. Every declared count is checked against the
// bytes that remain before anything is allocated; the header may be of any length.
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "formats/mesh_builder.h"

namespace voxshell {
namespace {

enum class Type { kNone, kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

Type type_named(std::string_view w) {
  struct Name {
    const char* a;
    const char* b;
    Type t;
  };
  static const Name kNames[] = {{"char", "int8", Type::kI8},      {"uchar", "uint8", Type::kU8},
                                {"short", "int16", Type::kI16},   {"ushort", "uint16", Type::kU16},
                                {"int", "int32", Type::kI32},     {"uint", "uint32", Type::kU32},
                                {"float", "float32", Type::kF32}, {"double", "float64", Type::kF64}};
  for (const Name& n : kNames)
    if (w == n.a || w == n.b) return n.t;
  return Type::kNone;
}

size_t type_size(Type t) {
  switch (t) {
    case Type::kI8:
    case Type::kU8:
      return 1;
    case Type::kI16:
    case Type::kU16:
      return 2;
    case Type::kI32:
    case Type::kU32:
    case Type::kF32:
      return 4;
    case Type::kF64:
      return 8;
    case Type::kNone:
      break;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::kNone;
  Type count_type = Type::kNone;  // kNone: a scalar
  bool list() const { return count_type != Type::kNone; }
};

struct Element {
  std::string name;
  uint64_t count = 0;
  uint64_t line = 0;
  std::vector<Property> properties;
  int x = -1, y = -1, z = -1, corners = -1;  // property indices
};

enum class Encoding { kAscii, kLittle, kBig };

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  size_t data_at = 0;
  uint64_t lines = 0;
};

StatusOr<Header> parse_header(std::string_view bytes, const MeshBuilder& b) {
  Header h;
  TextCursor c{bytes.data(), bytes.data() + bytes.size()};
  if (c.word() != "ply") return b.error({}, "not a PLY file (it does not start with 'ply')");
  c.next_line();
  bool format = false;
  for (;;) {
    if (c.done()) return b.error(c.place(), "the PLY header ends without 'end_header' (a truncated file)");
    c.skip_blanks();
    const FilePlace at = c.place();
    const std::string_view w = c.word();
    auto next_word = [&c] {
      c.skip_blanks();
      return c.word();
    };
    if (w == "end_header") {
      c.skip_blanks();
      if (!c.at_line_end()) return b.error(at, "text after 'end_header'");
      if (!format) return b.error(at, "the PLY header has no format line");
      c.next_line();
      h.data_at = size_t(c.p - bytes.data());
      h.lines = c.line;
      return h;
    } else if (w == "format") {
      const std::string_view kind = next_word();
      if (kind == "ascii") {
        h.encoding = Encoding::kAscii;
      } else if (kind == "binary_little_endian") {
        h.encoding = Encoding::kLittle;
      } else if (kind == "binary_big_endian") {
        h.encoding = Encoding::kBig;
      } else {
        return b.error(at, "unknown PLY format '" + token_at(kind.data(), c.end) +
                               "' (ascii, binary_little_endian or binary_big_endian)");
      }
      format = true;
    } else if (w == "element") {
      Element e;
      e.name = std::string(next_word());
      e.line = at.line;
      int64_t count = -1;
      c.skip_blanks();
      const char* start = c.p;
      if (e.name.empty() || scan_int(c.p, c.end, &count) != NumberScan::kOk || count < 0)
        return b.error(at, "a malformed element line (expected 'element NAME COUNT', found '" +
                               token_at(start, c.end) + "' as the count)");
      e.count = uint64_t(count);
      if (h.elements.size() >= 1024) return b.error(at, "more than 1024 elements in the PLY header");
      h.elements.push_back(std::move(e));
    } else if (w == "property") {
      if (h.elements.empty()) return b.error(at, "a property before any element");
      Element& e = h.elements.back();
      if (e.properties.size() >= 1024) return b.error(at, "more than 1024 properties in one PLY element");
      Property p;
      std::string_view t = next_word();
      if (t == "list") {
        p.count_type = type_named(next_word());
        t = next_word();
        if (p.count_type == Type::kNone || p.count_type == Type::kF32 || p.count_type == Type::kF64)
          return b.error(at, "a list property's count type must be an integer type");
      }
      p.type = type_named(t);
      if (p.type == Type::kNone)
        return b.error(at, "unknown PLY property type '" + token_at(t.data(), c.end) + "'");
      p.name = std::string(next_word());
      if (p.name.empty()) return b.error(at, "a property without a name");
      const int index = int(e.properties.size());
      if (!p.list()) {
        if (p.name == "x") e.x = index;
        if (p.name == "y") e.y = index;
        if (p.name == "z") e.z = index;
      } else if (p.name == "vertex_indices" || p.name == "vertex_index") {
        e.corners = index;
      }
      e.properties.push_back(std::move(p));
    } else if (w != "comment" && w != "obj_info" && !w.empty()) {
      return b.error(at, "unknown PLY header keyword '" + token_at(w.data(), c.end) + "'");
    }
    c.next_line();
  }
}

// One value of a data section, as a double (exact for every PLY integer type).
class Values {
 public:
  Values(std::string_view bytes, size_t at, Encoding e, uint64_t line)
      : c_{bytes.data() + at, bytes.data() + bytes.size(), line}, encoding_(e), begin_(bytes.data()) {}
  uint64_t remaining() const { return uint64_t(c_.end - c_.p); }
  FilePlace place() const {
    return encoding_ == Encoding::kAscii ? c_.place() : FilePlace{0, uint64_t(c_.p - begin_)};
  }
  Status read(const MeshBuilder& b, Type t, double* v, const char* what) {
    if (encoding_ == Encoding::kAscii) {
      c_.skip_space();
      if (c_.done())
        return b.error(c_.place(), std::string("the file ends where ") + what + " was expected (truncated)");
      return b.number(c_, v, what);
    }
    const size_t n = type_size(t);
    if (remaining() < n)
      return b.error(place(), std::string("the file ends inside ") + what + " (truncated)");
    unsigned char raw[8];
    std::memcpy(raw, c_.p, n);
    if ((encoding_ == Encoding::kBig) == (std::endian::native == std::endian::little))
      for (size_t i = 0; i < n / 2; ++i) std::swap(raw[i], raw[n - 1 - i]);
    c_.p += n;
    switch (t) {
      case Type::kI8:
        *v = double(int8_t(raw[0]));
        break;
      case Type::kU8:
        *v = double(raw[0]);
        break;
      case Type::kI16:
        *v = load<int16_t>(raw);
        break;
      case Type::kU16:
        *v = load<uint16_t>(raw);
        break;
      case Type::kI32:
        *v = load<int32_t>(raw);
        break;
      case Type::kU32:
        *v = load<uint32_t>(raw);
        break;
      case Type::kF32:
        *v = load<float>(raw);
        break;
      case Type::kF64:
        *v = load<double>(raw);
        break;
      case Type::kNone:
        break;
    }
    return Status::Ok();
  }
  // What is left after the last element: only white space in an ASCII file, nothing in a binary one.
  bool only_space_left() {
    if (encoding_ == Encoding::kAscii) c_.skip_space();
    return c_.done();
  }

 private:
  template <class T>
  static double load(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof v);
    return double(v);
  }
  TextCursor c_;
  Encoding encoding_;
  const char* begin_;
};

int64_t as_index(double v) {  // a list count or vertex index; fractions and out-of-range values stay invalid
  if (!(v == std::floor(v))) return -1;
  if (v >= 9.2e18) return INT64_MAX;
  if (v <= -9.2e18) return INT64_MIN + 1;
  return int64_t(v);
}

}  // namespace

StatusOr<TriangleMesh> parse_ply(std::string_view bytes, const std::string& path) {
  MeshBuilder b(path);
  ASSIGN_OR_RETURN(Header h, parse_header(bytes, b));
  Values in(bytes, h.data_at, h.encoding, h.lines);
  const bool ascii = h.encoding == Encoding::kAscii;
  std::vector<int64_t> corners;
  for (const Element& e : h.elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    if (is_vertex && (e.x < 0 || e.y < 0 || e.z < 0))
      return b.error({e.line, 0}, "the vertex element has no x, y and z properties");
    if (is_face && e.corners < 0) return b.error({e.line, 0}, "the face element has no vertex_indices list");
    // The least each element can take: a byte and a separator per ASCII value, the scalars and list counts
    // of a binary one.
    uint64_t least = 0;
    for (const Property& p : e.properties) least += ascii ? 2 : type_size(p.list() ? p.count_type : p.type);
    RETURN_IF_ERROR(
        b.check_count(("'" + e.name + "' elements").c_str(), e.count, in.remaining(), least, {e.line, 0}));
    if (is_vertex) b.reserve(e.count, 0);
    for (uint64_t k = 0; k < e.count; ++k) {
      const FilePlace at = in.place();
      double xyz[3] = {0, 0, 0};
      corners.clear();
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        double v = 0;
        if (!p.list()) {
          RETURN_IF_ERROR(in.read(b, p.type, &v, "a property value"));
          if (is_vertex && int(i) == e.x) xyz[0] = v;
          if (is_vertex && int(i) == e.y) xyz[1] = v;
          if (is_vertex && int(i) == e.z) xyz[2] = v;
          continue;
        }
        RETURN_IF_ERROR(in.read(b, p.count_type, &v, "a list count"));
        const int64_t n = as_index(v);
        const uint64_t item = ascii ? 2 : type_size(p.type);
        if (n < 0 || uint64_t(n) > in.remaining() / item)
          return b.error(at, "a list declares " + std::to_string(n) + " items, more than the " +
                                 std::to_string(in.remaining()) +
                                 " remaining bytes hold (truncated or corrupt)");
        const bool keep = is_face && int(i) == e.corners;
        for (int64_t j = 0; j < n; ++j) {
          RETURN_IF_ERROR(in.read(b, p.type, &v, "a list item"));
          if (keep) corners.push_back(as_index(v));
        }
      }
      if (is_vertex) RETURN_IF_ERROR(b.vertex(xyz[0], xyz[1], xyz[2], at));
      if (is_face) RETURN_IF_ERROR(b.face(corners.data(), corners.size(), at));
    }
  }
  if (!in.only_space_left())
    return b.error(in.place(),
                   std::to_string(in.remaining()) +
                       " bytes follow the last element the header declares; its counts are wrong or "
                       "the file is corrupt");
  return b.take();
}

}  // namespace voxshell
