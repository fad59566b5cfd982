// What every mesh reader shares, whatever the format: strict number scanning and one validity rule per
// property. A coordinate is a finite double within +-kMaxMeshCoordinate; a face has at least 3 corners, each
// an existing vertex; a count is checked against the bytes that remain before anything is allocated. Errors
// name the file, the place (line or byte offset) and the problem.
#pragma once
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "core/triangle_mesh.h"

namespace voxshell {

// Beyond this a coordinate is corrupt or in units voxshell cannot grid (mesh units): 1e12 keeps a voxel of
// 1e-4 of the extent representable with margins in double and in the voxmap's float corners.
inline constexpr double kMaxMeshCoordinate = 1e12;
// Indices are 32-bit: at most this many vertices.
inline constexpr uint64_t kMaxMeshVertices = 0xFFFFFFFEu;

// A place in the file for a message: a line (text formats) or a byte offset (binary formats).
struct FilePlace {
  uint64_t line = 0, byte = 0;
  std::string str() const;  // "line 12: " or "byte 1234: " (empty when neither is known)
};

// Line-wise reading of a text mesh: blanks are spaces, tabs, \r, \v and \f.
struct TextCursor {
  const char* p;
  const char* end;
  uint64_t line = 1;
  bool done() const { return p >= end; }
  void skip_blanks() {
    while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f')) ++p;
  }
  bool at_line_end() const { return p >= end || *p == '\n'; }
  void next_line() {
    while (p < end && *p != '\n') ++p;
    if (p < end) ++p, ++line;
  }
  // Skips blanks and newlines (counting lines) and, when comment is not 0, comments to the end of the line.
  void skip_space(char comment = 0) {
    for (;;) {
      skip_blanks();
      if (p < end && *p == '\n') {
        ++p, ++line;
      } else if (comment && p < end && *p == comment) {
        next_line();
      } else {
        return;
      }
    }
  }
  std::string_view word() {
    const char* b = p;
    while (p < end && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == '\v' || *p == '\f')) ++p;
    return {b, size_t(p - b)};
  }
  FilePlace place() const { return {line, 0}; }
};

class MeshBuilder {
 public:
  explicit MeshBuilder(const std::string& path) : path_(path) {}

  // The validity rule for a position; stores it.
  Status vertex(double x, double y, double z, const FilePlace& at);
  // corners: 0-based indices as read (int64, so that a negative or huge one is reported, not wrapped); fans
  // polygons from their first corner. base: 0 or 1, how the format numbers vertices (for messages).
  Status face(const int64_t* corners, size_t n, const FilePlace& at, int base = 0);
  // Declared element counts against the bytes that remain: each element takes at least min_bytes.
  Status check_count(const char* what, uint64_t count, uint64_t remaining, uint64_t min_bytes,
                     const FilePlace& at) const;
  void reserve(uint64_t vertices, uint64_t faces);

  Status error(const FilePlace& at, const std::string& what) const;
  // A number on the cursor's line (blanks skipped first), or the error naming what was expected and found.
  Status number(TextCursor& c, double* v, const char* what, std::string_view delimiters = {}) const;
  Status integer(TextCursor& c, int64_t* v, const char* what, std::string_view delimiters = {}) const;
  size_t vertex_count() const { return mesh_.vertices.size(); }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  const std::string& path_;
  TriangleMesh mesh_;
};

// Strict text numbers: what std::from_chars reads, with an optional leading '+', then a delimiter (blank,
// end of line, end of input or one of the extra delimiters). A magnitude past double range is an error; an
// underflow reads as the nearest representable value.
enum class NumberScan { kOk, kNotANumber, kOutOfRange };
NumberScan scan_double(const char*& p, const char* end, double* out, std::string_view delimiters = {});
NumberScan scan_int(const char*& p, const char* end, int64_t* out, std::string_view delimiters = {});
// The token at p (up to the next blank), for a message; at most 40 characters.
std::string token_at(const char* p, const char* end);

// Readers by format (formats/mesh_obj.cpp, mesh_stl.cpp, mesh_ply.cpp, mesh_off.cpp): bytes into a mesh as
// the file lists it (no welding); path names the file in messages.
StatusOr<TriangleMesh> parse_obj(std::string_view bytes, const std::string& path);
StatusOr<TriangleMesh> parse_stl(std::string_view bytes, const std::string& path);
StatusOr<TriangleMesh> parse_ply(std::string_view bytes, const std::string& path);
StatusOr<TriangleMesh> parse_off(std::string_view bytes, const std::string& path);

}  // namespace voxshell
