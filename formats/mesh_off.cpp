// OFF (the Geomview Object File Format, as in Geomview's manual, "OFF Files"), ASCII: the [ST][C][N]OFF
// keywords, '#' comments, counts on the keyword's line or after it, vertex lines whose first three numbers
// are the position (normals, colours and texture coordinates after them are skipped), and face lines
// "n i0 .. i(n-1) [colour]". The header's counts are checked against the bytes that follow before anything is
// allocated, and the body must hold exactly the vertices and faces they declare. 4OFF, nOFF and binary OFF
// are refused by name.
#include <string>
#include <vector>

#include "formats/mesh_builder.h"

namespace voxshell {
namespace {

bool line_has_more(TextCursor& c) {
  c.skip_blanks();
  return !(c.at_line_end() || *c.p == '#');
}

// Numbers after the ones a line needs (normals, colours, texture coordinates): numbers, nothing else.
Status skip_extra_numbers(const MeshBuilder& b, TextCursor& c, const char* what) {
  while (line_has_more(c)) {
    double extra;
    RETURN_IF_ERROR(b.number(c, &extra, what));
  }
  c.next_line();
  return Status::Ok();
}

}  // namespace

StatusOr<TriangleMesh> parse_off(std::string_view bytes, const std::string& path) {
  MeshBuilder b(path);
  TextCursor c{bytes.data(), bytes.data() + bytes.size()};
  c.skip_space('#');
  const FilePlace head = c.place();
  const std::string_view keyword = c.word();
  const size_t off = keyword.rfind("OFF");
  if (off == std::string_view::npos || off + 3 != keyword.size())
    return b.error(head, "not an OFF file (it does not start with an OFF keyword)");
  std::string_view prefix = keyword.substr(0, off);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (!prefix.empty() && prefix[0] == 'C') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix[0] == 'N') prefix.remove_prefix(1);
  if (!prefix.empty())
    return b.error(head, token_at(keyword.data(), c.end) +
                             " files are not supported (only 3D OFF: OFF, COFF, NOFF, STOFF and their "
                             "combinations); convert the file to PLY");
  if (line_has_more(c)) {
    const char* start = c.p;
    if (c.word() == "BINARY")
      return b.error(head, "binary OFF is not supported; convert the file to ASCII OFF or PLY");
    c.p = start;
  }
  int64_t nv = -1, nf = -1, ne = 0;
  c.skip_space('#');
  const FilePlace counts = c.place();
  if (c.done()) return b.error(counts, "the OFF header has no vertex and face counts (a truncated file)");
  RETURN_IF_ERROR(b.integer(c, &nv, "the vertex count"));
  RETURN_IF_ERROR(b.integer(c, &nf, "the face count"));
  if (line_has_more(c)) RETURN_IF_ERROR(b.integer(c, &ne, "the edge count"));
  if (line_has_more(c))
    return b.error(counts,
                   "unexpected '" + token_at(c.p, c.end) + "' after the vertex, face and edge counts");
  if (nv < 0 || nf < 0 || ne < 0)
    return b.error(counts, "a negative count in the OFF header (" + std::to_string(nv) + " " +
                               std::to_string(nf) + " " + std::to_string(ne) + ")");
  c.next_line();
  // Each vertex line takes at least "0 0 0\n" (6 bytes), each face "3 0 0 0\n" (8).
  const uint64_t remaining = uint64_t(c.end - c.p);
  RETURN_IF_ERROR(b.check_count("vertices", uint64_t(nv), remaining, 6, counts));
  RETURN_IF_ERROR(b.check_count("faces", uint64_t(nf), remaining - 6 * uint64_t(nv), 8, counts));
  b.reserve(uint64_t(nv), uint64_t(nf));
  for (int64_t k = 0; k < nv; ++k) {
    c.skip_space('#');
    if (c.done())
      return b.error(c.place(), "the file ends after " + std::to_string(k) + " of the " + std::to_string(nv) +
                                    " vertices its header declares (truncated)");
    const FilePlace at = c.place();
    double v[3];
    for (double& x : v) RETURN_IF_ERROR(b.number(c, &x, "a vertex coordinate"));
    RETURN_IF_ERROR(b.vertex(v[0], v[1], v[2], at));
    RETURN_IF_ERROR(skip_extra_numbers(b, c, "a number (a normal, colour or texture coordinate)"));
  }
  std::vector<int64_t> corners;
  for (int64_t k = 0; k < nf; ++k) {
    c.skip_space('#');
    if (c.done())
      return b.error(c.place(), "the file ends after " + std::to_string(k) + " of the " + std::to_string(nf) +
                                    " faces its header declares (truncated)");
    const FilePlace at = c.place();
    int64_t n = 0;
    RETURN_IF_ERROR(b.integer(c, &n, "a face's corner count"));
    if (n < 0 || uint64_t(n) > uint64_t(c.end - c.p) / 2)
      return b.error(
          at, "a face declares " + std::to_string(n) + " corners, more than the rest of the file holds");
    corners.resize(size_t(n));
    for (int64_t& i : corners) RETURN_IF_ERROR(b.integer(c, &i, "a vertex index"));
    RETURN_IF_ERROR(b.face(corners.data(), corners.size(), at));
    RETURN_IF_ERROR(skip_extra_numbers(b, c, "a number (a face colour)"));
  }
  c.skip_space('#');
  if (!c.done())
    return b.error(c.place(), "'" + token_at(c.p, c.end) + "' after the " + std::to_string(nv) +
                                  " vertices and " + std::to_string(nf) +
                                  " faces the header declares; its counts are wrong");
  return b.take();
}

}  // namespace voxshell
