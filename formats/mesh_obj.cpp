// Wavefront OBJ geometry (the "v" and "f" statements of the format's Appendix B1 of the Advanced Visualizer
// manual): positions in double, faces by 1-based or negative (relative) indices, "v/vt/vn" corners, "\"
// line continuations. Everything else (normals, texture coordinates, groups, materials, lines, free-form
// geometry) carries nothing a voxmap needs and is skipped. A corner must name a vertex listed before it.
#include <string>
#include <vector>

#include "formats/mesh_builder.h"

namespace voxshell {
namespace {

bool continues(TextCursor& c) {  // a '\' that ends the line joins it to the next
  if (c.p < c.end && *c.p == '\\') {
    const char* q = c.p + 1;
    while (q < c.end && (*q == ' ' || *q == '\t' || *q == '\r')) ++q;
    if (q >= c.end || *q == '\n') {
      c.p = q;
      c.next_line();
      return true;
    }
  }
  return false;
}

bool at_statement_end(TextCursor& c) {
  for (;;) {
    c.skip_blanks();
    if (!continues(c)) break;
  }
  return c.at_line_end() || *c.p == '#';
}

Status read_vertex(MeshBuilder& b, TextCursor& c) {
  const FilePlace at = c.place();
  double xyz[3];
  for (double& v : xyz) {
    at_statement_end(c);
    RETURN_IF_ERROR(b.number(c, &v, "a vertex coordinate"));
  }
  // An optional w, or r g b colours: numbers, nothing else.
  while (!at_statement_end(c)) {
    double extra;
    RETURN_IF_ERROR(b.number(c, &extra, "a number (w or a colour) or the end of the vertex line"));
  }
  return b.vertex(xyz[0], xyz[1], xyz[2], at);
}

Status read_face(MeshBuilder& b, TextCursor& c, std::vector<int64_t>& corners) {
  const FilePlace at = c.place();
  corners.clear();
  const int64_t listed = int64_t(b.vertex_count());
  while (!at_statement_end(c)) {
    int64_t k = 0;
    RETURN_IF_ERROR(b.integer(c, &k, "a vertex index", "/"));
    // The texture and normal indices that may follow ("/vt/vn", "//vn") name nothing a voxmap needs.
    while (c.p < c.end && (*c.p == '/' || (*c.p >= '0' && *c.p <= '9') || *c.p == '-' || *c.p == '+')) ++c.p;
    if (!(c.at_line_end() || *c.p == ' ' || *c.p == '\t' || *c.p == '\r' || *c.p == '#' || *c.p == '\\'))
      return b.error(c.place(),
                     "a face corner '" + token_at(c.p, c.end) + "' is not of the form v, v/vt or v/vt/vn");
    if (k == 0) return b.error(at, "a face refers to vertex 0; OBJ counts vertices from 1");
    // Negative indices count back from the last vertex listed so far.
    corners.push_back(k > 0 ? k - 1 : listed + k);
  }
  return b.face(corners.data(), corners.size(), at, 1);
}

}  // namespace

StatusOr<TriangleMesh> parse_obj(std::string_view bytes, const std::string& path) {
  MeshBuilder b(path);
  TextCursor c{bytes.data(), bytes.data() + bytes.size()};
  std::vector<int64_t> corners;
  while (!c.done()) {
    c.skip_blanks();
    const std::string_view word = c.word();
    if (word == "v") {
      RETURN_IF_ERROR(read_vertex(b, c));
    } else if (word == "f" || word == "fo") {
      RETURN_IF_ERROR(read_face(b, c, corners));
    } else if (!word.empty() && word[0] != '#') {
      // Any other statement, continuation lines included.
      while (!c.at_line_end()) {
        if (*c.p == '\\' && continues(c)) continue;
        ++c.p;
      }
    }
    if (!word.empty() && word[0] == '#') {
      c.next_line();
      continue;
    }
    c.skip_blanks();
    if (!c.at_line_end() && *c.p != '#')
      return b.error(c.place(), "unexpected '" + token_at(c.p, c.end) + "' at the end of a statement");
    c.next_line();
  }
  return b.take();
}

}  // namespace voxshell
