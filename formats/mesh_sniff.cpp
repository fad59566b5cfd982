// Checks a mesh file's header before OpenMesh parses it, and what the header promises afterwards. OpenMesh
// 9's readers can hang on a truncated PLY header and silently read part of a truncated file; this catches
// both, so that a bad file gets a clear error naming the problem.
#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "formats/mesh.h"

namespace voxshell {
namespace {

Status bad(const std::string& path, const std::string& what) {
  return {Code::kInvalidInput, path + ": " + what};
}

std::string read_prefix(const std::string& path, size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), std::streamsize(n));
  s.resize(size_t(in.gcount()));
  return s;
}

}  // namespace

// expected_faces: set to the face count the header declares, or -1 when the format declares none.
Status sniff_mesh_file(const std::string& path, const std::string& ext, int64_t* expected_faces) {
  *expected_faces = -1;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return bad(path, "cannot open the mesh");
  const uint64_t size = uint64_t(st.st_size);
  // OpenMesh reserves memory for, and loops over, every element a header declares: refuse counts that cannot
  // fit in the file (each ASCII vertex takes at least 6 bytes, "0 0 0\n"; a binary one 12).
  auto plausible_counts = [size](int64_t nv, int64_t nf, uint64_t vbytes, uint64_t fbytes) {
    return nv >= 0 && nf >= 0 && uint64_t(nv) <= size / vbytes && uint64_t(nf) <= size / fbytes;
  };
  if (ext == "ply") {
    const std::string head = read_prefix(path, 1 << 16);
    if (head.compare(0, 3, "ply") != 0) return bad(path, "not a PLY file (it does not start with 'ply')");
    const size_t end = head.find("end_header");
    if (end == std::string::npos)
      return bad(path, "the PLY header is truncated or corrupt (no end_header in the first 64 KiB)");
    std::istringstream lines(head.substr(0, end));
    std::string line;
    bool format = false, binary = false;
    int64_t vertices = 0;
    while (std::getline(lines, line)) {
      std::istringstream ls(line);
      std::string word, name;
      ls >> word;
      if (word == "format") {
        std::string kind;
        ls >> kind;
        if (kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian")
          return bad(path, "unknown PLY format '" + kind + "'");
        format = true;
        binary = kind != "ascii";
      } else if (word == "element") {
        int64_t count = -1;
        ls >> name >> count;
        if (!ls || count < 0) return bad(path, "a PLY element line is malformed: '" + line + "'");
        if (name == "face") *expected_faces = count;
        if (name == "vertex") vertices = count;
      }
    }
    if (!format) return bad(path, "the PLY header has no format line");
    if (!plausible_counts(vertices, *expected_faces, binary ? 12 : 6, binary ? 13 : 8))
      return bad(
          path,
          "the PLY header declares more vertices or faces than the file can hold; truncated or corrupt");
  } else if (ext == "stl") {
    const std::string head = read_prefix(path, 1024);
    uint32_t count = 0;
    if (size >= 84) std::memcpy(&count, read_prefix(path, 84).data() + 80, 4);
    const bool binary_size = size >= 84 && size == 84 + 50ull * count;
    const bool says_solid = head.compare(0, 5, "solid") == 0;
    const bool has_nul = head.find('\0') != std::string::npos;
    if (binary_size) {
      *expected_faces = count;
    } else if (!says_solid || has_nul) {
      if (size < 84) return bad(path, "a binary STL needs at least 84 bytes; the file is truncated");
      return bad(path, "truncated or corrupt binary STL: its header declares " + std::to_string(count) +
                           " triangles (" + std::to_string(84 + 50ull * count) + " bytes) but the file has " +
                           std::to_string(size) + " bytes");
    } else {
      // ASCII: a complete file ends with 'endsolid'.
      std::ifstream in(path, std::ios::binary);
      const uint64_t tail = std::min<uint64_t>(size, 4096);
      in.seekg(std::streamoff(size - tail));
      std::string t(tail, '\0');
      in.read(t.data(), std::streamsize(tail));
      if (t.find("endsolid") == std::string::npos)
        return bad(path, "truncated ASCII STL (no 'endsolid' at the end of the file)");
    }
  } else if (ext == "off") {
    std::istringstream in(read_prefix(path, 1 << 16));
    std::string word;
    in >> word;
    if (word.find("OFF") == std::string::npos) return bad(path, "not an OFF file (no OFF keyword)");
    if (word.find("BINARY") == std::string::npos) {
      std::string tok;
      // Skip comment lines between the keyword and the counts.
      while (in >> tok && tok[0] == '#') in.ignore(1 << 16, '\n');
      int64_t nv = -1, nf = -1;
      try {
        nv = std::stoll(tok);
      } catch (...) {
      }
      in >> nf;
      if (nv < 0 || nf < 0) return bad(path, "the OFF header has no vertex and face counts");
      if (!plausible_counts(nv, nf, 6, 8))
        return bad(
            path,
            "the OFF header declares more vertices or faces than the file can hold; truncated or corrupt");
      *expected_faces = nf;
    }
  }
  return Status::Ok();
}

}  // namespace voxshell
