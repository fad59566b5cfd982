// STL (3D Systems' StereoLithography Interface Specification, 1989), ASCII and binary. A file is binary when
// its size is exactly 84 + 50 * (the count at byte 80): many binary exporters begin their header with
// "solid" too. Positions are read in double (ASCII) or float32 (binary, as the format stores them); facet
// normals are not read, the vertex order says the orientation. An ASCII facet holds exactly 3 vertices.
#include <bit>
#include <cstring>
#include <string>

#include "formats/mesh_builder.h"

namespace voxshell {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the binary STL reader assumes a little-endian host");

bool same_word(std::string_view w, const char* keyword) {  // ASCII STL keywords in any case
  const size_t n = std::strlen(keyword);
  if (w.size() != n) return false;
  for (size_t i = 0; i < n; ++i)
    if ((w[i] | 0x20) != keyword[i]) return false;
  return true;
}

StatusOr<TriangleMesh> parse_binary(std::string_view bytes, MeshBuilder& b, uint32_t count) {
  b.reserve(3ull * count, count);
  for (uint64_t t = 0; t < count; ++t) {
    const char* rec = bytes.data() + 84 + 50 * t;
    int64_t corners[3];
    for (int k = 0; k < 3; ++k) {
      float v[3];
      std::memcpy(v, rec + 12 + 12 * k, sizeof v);
      corners[k] = int64_t(b.vertex_count());
      RETURN_IF_ERROR(b.vertex(v[0], v[1], v[2], {0, uint64_t(rec + 12 + 12 * k - bytes.data())}));
    }
    RETURN_IF_ERROR(b.face(corners, 3, {0, 84 + 50 * t}));
  }
  return b.take();
}

Status expect_word(MeshBuilder& b, TextCursor& c, const char* keyword, const char* context) {
  c.skip_space();
  if (c.done())
    return b.error(c.place(), std::string("the file ends ") + context + " (a truncated ASCII STL)");
  const char* start = c.p;
  if (!same_word(c.word(), keyword))
    return b.error(c.place(), "expected '" + std::string(keyword) + "' " + context + " but found '" +
                                  token_at(start, c.end) + "'");
  return Status::Ok();
}

Status read_facet(MeshBuilder& b, TextCursor& c) {
  const FilePlace at = c.place();
  // The facet normal is not used (and exporters write NaN for degenerate facets): the rest of its line.
  RETURN_IF_ERROR(expect_word(b, c, "normal", "after 'facet'"));
  c.next_line();
  RETURN_IF_ERROR(expect_word(b, c, "outer", "inside a facet"));
  RETURN_IF_ERROR(expect_word(b, c, "loop", "after 'outer'"));
  int64_t corners[3];
  int n = 0;
  for (;;) {
    c.skip_space();
    if (c.done()) return b.error(c.place(), "the file ends inside a facet (a truncated ASCII STL)");
    const char* start = c.p;
    const std::string_view w = c.word();
    if (same_word(w, "endloop")) break;
    if (!same_word(w, "vertex"))
      return b.error(c.place(), "expected 'vertex' or 'endloop' but found '" + token_at(start, c.end) + "'");
    if (n == 3) return b.error(at, "a facet with more than 3 vertices; an STL facet has exactly 3");
    double v[3];
    for (double& x : v) RETURN_IF_ERROR(b.number(c, &x, "a vertex coordinate"));
    corners[n++] = int64_t(b.vertex_count());
    RETURN_IF_ERROR(b.vertex(v[0], v[1], v[2], c.place()));
  }
  if (n != 3)
    return b.error(at, "a facet with " + std::to_string(n) + " vertices; an STL facet has exactly 3");
  RETURN_IF_ERROR(expect_word(b, c, "endfacet", "after 'endloop'"));
  return b.face(corners, 3, at);
}

StatusOr<TriangleMesh> parse_ascii(std::string_view bytes, MeshBuilder& b) {
  TextCursor c{bytes.data(), bytes.data() + bytes.size()};
  RETURN_IF_ERROR(expect_word(b, c, "solid", "at the start"));
  c.next_line();  // the solid's name
  for (;;) {
    c.skip_space();
    if (c.done()) return b.error(c.place(), "the file ends without 'endsolid' (a truncated ASCII STL)");
    const char* start = c.p;
    const std::string_view w = c.word();
    if (same_word(w, "facet")) {
      RETURN_IF_ERROR(read_facet(b, c));
    } else if (same_word(w, "endsolid")) {
      c.next_line();
      c.skip_space();
      if (c.done()) break;
      // Some exporters write one solid per part into the same file.
      RETURN_IF_ERROR(expect_word(b, c, "solid", "after 'endsolid'"));
      c.next_line();
    } else {
      return b.error(c.place(), "expected 'facet' or 'endsolid' but found '" + token_at(start, c.end) + "'");
    }
  }
  return b.take();
}

}  // namespace

StatusOr<TriangleMesh> parse_stl(std::string_view bytes, const std::string& path) {
  MeshBuilder b(path);
  const uint64_t size = bytes.size();
  uint32_t count = 0;
  if (size >= 84) std::memcpy(&count, bytes.data() + 80, 4);
  if (size >= 84 && size == 84 + 50ull * count) return parse_binary(bytes, b, count);
  size_t start = 0;
  while (start < size &&
         (bytes[start] == ' ' || bytes[start] == '\t' || bytes[start] == '\r' || bytes[start] == '\n'))
    ++start;
  const std::string_view head = bytes.substr(start, 512);
  const bool says_solid = head.size() >= 5 && same_word(head.substr(0, 5), "solid");
  if (!says_solid || head.find('\0') != std::string_view::npos) {
    if (size < 84)
      return b.error({}, "not an ASCII STL (no 'solid') and too short for a binary one (84 bytes at least)");
    return b.error({}, "a truncated or corrupt binary STL: its header declares " + std::to_string(count) +
                           " triangles (" + std::to_string(84 + 50ull * count) + " bytes) but the file has " +
                           std::to_string(size) + " bytes");
  }
  return parse_ascii(bytes, b);
}

}  // namespace voxshell
