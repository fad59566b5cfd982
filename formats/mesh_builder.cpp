#include "formats/mesh_builder.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace voxshell {

std::string FilePlace::str() const {
  if (line) return "line " + std::to_string(line) + ": ";
  if (byte) return "byte " + std::to_string(byte) + ": ";
  return "";
}

Status MeshBuilder::error(const FilePlace& at, const std::string& what) const {
  return {Code::kInvalidInput, path_ + ": " + at.str() + what};
}

namespace {
std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace

Status MeshBuilder::vertex(double x, double y, double z, const FilePlace& at) {
  const uint64_t index = mesh_.vertices.size();
  if (index >= kMaxMeshVertices)
    return error(at, "more than " + std::to_string(kMaxMeshVertices) +
                         " vertices; voxshell's meshes index vertices in 32 bits (split the file)");
  for (double c : {x, y, z}) {
    if (!std::isfinite(c))
      return error(at, "vertex " + std::to_string(index) + " has a non-finite coordinate (" + number_text(c) +
                           "); the file is corrupt");
    if (std::fabs(c) > kMaxMeshCoordinate)
      return error(at, "vertex " + std::to_string(index) + " has the coordinate " + number_text(c) +
                           ", beyond the +-1e12 mesh units voxshell accepts; the file is corrupt or in the "
                           "wrong units");
  }
  mesh_.vertices.push_back({x, y, z});
  return Status::Ok();
}

Status MeshBuilder::face(const int64_t* corners, size_t n, const FilePlace& at, int base) {
  if (n < 3)
    return error(at, "a face with " + std::to_string(n) + " corner" + (n == 1 ? "" : "s") +
                         "; a face needs at least 3 (the file is corrupt)");
  const int64_t count = int64_t(mesh_.vertices.size());
  for (size_t i = 0; i < n; ++i)
    if (corners[i] < 0 || corners[i] >= count) {
      const std::string range = count ? "; the file has " + std::to_string(count) + " vertices (" +
                                            std::to_string(base) + " to " + std::to_string(count - 1 + base) +
                                            ")"
                                      : "; no vertex precedes it";
      return error(at, "a face refers to vertex " + std::to_string(corners[i] + base) + range);
    }
  if (n > 3) ++mesh_.polygons_triangulated;
  for (size_t i = 1; i + 1 < n; ++i)
    mesh_.triangles.push_back({uint32_t(corners[0]), uint32_t(corners[i]), uint32_t(corners[i + 1])});
  return Status::Ok();
}

Status MeshBuilder::check_count(const char* what, uint64_t count, uint64_t remaining, uint64_t min_bytes,
                                const FilePlace& at) const {
  if (min_bytes && count > remaining / min_bytes)
    return error(at, "the header declares " + std::to_string(count) + " " + what + " but the " +
                         std::to_string(remaining) + " bytes that follow can hold at most " +
                         std::to_string(remaining / min_bytes) + "; the file is truncated or corrupt");
  return Status::Ok();
}

void MeshBuilder::reserve(uint64_t vertices, uint64_t faces) {
  mesh_.vertices.reserve(size_t(vertices));
  mesh_.triangles.reserve(size_t(faces));
}

namespace {
bool is_delimiter(char c, std::string_view extra) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f' ||
         extra.find(c) != std::string_view::npos;
}
}  // namespace

NumberScan scan_double(const char*& p, const char* end, double* out, std::string_view delimiters) {
  const char* b = p;
  if (b < end && *b == '+') ++b;
  if (b != p && b < end && (*b == '+' || *b == '-')) return NumberScan::kNotANumber;  // "++1", "+-1"
  double v = 0;
  auto [q, ec] = std::from_chars(b, end, v, std::chars_format::general);
  if (ec == std::errc::invalid_argument) return NumberScan::kNotANumber;
  if (q < end && !is_delimiter(*q, delimiters)) return NumberScan::kNotANumber;  // "1.0.0", "2x"
  if (ec == std::errc::result_out_of_range) {
    // Past double range, or an underflow: strtod tells them apart (it needs a terminated copy).
    std::string copy(b, q);
    v = std::strtod(copy.c_str(), nullptr);
    if (std::isinf(v)) return NumberScan::kOutOfRange;
  }
  *out = v;
  p = q;
  return NumberScan::kOk;
}

NumberScan scan_int(const char*& p, const char* end, int64_t* out, std::string_view delimiters) {
  const char* b = p;
  if (b < end && *b == '+') ++b;
  if (b < end && (*b == '+' || *b == '-') && b != p) return NumberScan::kNotANumber;
  int64_t v = 0;
  auto [q, ec] = std::from_chars(b, end, v);
  if (ec == std::errc::invalid_argument) return NumberScan::kNotANumber;
  if (q < end && !is_delimiter(*q, delimiters)) return NumberScan::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberScan::kOutOfRange;
  *out = v;
  p = q;
  return NumberScan::kOk;
}

std::string token_at(const char* p, const char* end) {
  const char* q = p;
  while (q < end && q - p < 40 && !is_delimiter(*q, {})) ++q;
  std::string t(p, q);
  for (char& c : t)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return t + (q < end && !is_delimiter(*q, {}) ? "..." : "");
}

}  // namespace voxshell

namespace voxshell {
namespace {
template <class T, class Scan>
Status scan_on_line(const MeshBuilder& b, TextCursor& c, T* v, const char* what, std::string_view delimiters,
                    Scan scan, const char* kind) {
  c.skip_blanks();
  if (c.at_line_end())
    return b.error(c.place(), "the line ends where " + std::string(what) + " was expected");
  const char* start = c.p;
  switch (scan(c.p, c.end, v, delimiters)) {
    case NumberScan::kOk:
      return Status::Ok();
    case NumberScan::kOutOfRange:
      return b.error(c.place(),
                     std::string(what) + " '" + token_at(start, c.end) + "' is out of range for " + kind);
    case NumberScan::kNotANumber:
      break;
  }
  return b.error(c.place(), "expected " + std::string(what) + " but found '" + token_at(start, c.end) + "'");
}
}  // namespace

Status MeshBuilder::number(TextCursor& c, double* v, const char* what, std::string_view delimiters) const {
  return scan_on_line(*this, c, v, what, delimiters, scan_double, "a double");
}
Status MeshBuilder::integer(TextCursor& c, int64_t* v, const char* what, std::string_view delimiters) const {
  return scan_on_line(*this, c, v, what, delimiters, scan_int, "a 64-bit integer");
}

}  // namespace voxshell
