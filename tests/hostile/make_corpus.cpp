// The malformed corpus (issue 20): files generated from the shared meshes and from voxshell's own .vxm and
// .vps files, each a way a file can be wrong: truncations, bit flips, huge and negative declared counts,
// NaN, infinite and huge values, numbers that are not numbers, faces that name missing vertices, facets of
// the wrong size, glTF files that nest too deep, instance a child twice, loop, reach outside their folder or
// name Draco attributes that do not exist, and voxshell files with tampered headers and payloads whose
// checksums are recomputed (so that only the sanity checks can refuse them).
//
//   voxshell_hostile_corpus MESH_DIR OUT_DIR
//
// writes the files and OUT_DIR/MANIFEST.tsv, a line per file: name, expect, commands. expect is "reject" (the
// file is corrupt: every command that reads it must exit 1), "accept" (a valid file: exit 0) or "any" (a bit
// flip may leave a valid file: exit 0 or 1). commands is "all" or "cheap" (a large source: only the
// commands that read it without voxelizing). tests/hostile/run_corpus runs them. Deterministic: the same
// files on every run.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "benchmarks/analytic_shapes.h"
#include "formats/atomic_file.h"
#include "formats/mesh.h"
#include "formats/pointshell_file.h"
#include "formats/voxmap_file.h"
#include "pointshell/point_shell.h"
#include "voxelizer/voxelize.h"
#include "voxshell/vps_layout.h"
#include "voxshell/vxm_layout.h"

namespace voxshell {
namespace {

struct Corpus {
  std::string dir;
  std::ofstream manifest;
  int files = 0;
  void add(const std::string& name, const std::string& bytes, const char* expect,
           const char* commands = "all") {
    std::ofstream(dir + "/" + name, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    manifest << name << '\t' << expect << '\t' << commands << '\n';
    ++files;
  }
};

uint64_t splitmix(uint64_t& s) {
  uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string flip_bits(std::string s, int flips, uint64_t seed, size_t from = 0) {
  if (s.size() <= from) return s;
  for (int i = 0; i < flips; ++i) {
    const size_t at = from + splitmix(seed) % (s.size() - from);
    s[at] = char(s[at] ^ (1 << (splitmix(seed) % 8)));
  }
  return s;
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  s.append(b, sizeof v);
}
template <class T>
void put_at(std::string& s, size_t at, T v) {
  std::memcpy(&s[at], &v, sizeof v);
}
template <class T>
T get_at(const std::string& s, size_t at) {
  T v;
  std::memcpy(&v, &s[at], sizeof v);
  return v;
}

// Replaces the first occurrence of `what` after `from` (nothing when absent).
std::string replace_first(std::string s, const std::string& what, const std::string& with, size_t from = 0) {
  const size_t at = s.find(what, from);
  if (at != std::string::npos) s.replace(at, what.size(), with);
  return s;
}

// Writers for the formats the shared meshes lack (ASCII and big-endian PLY, ASCII STL, a small GLB).
std::string ply_of(const TriangleMesh& m, const char* format) {
  std::string s =
      std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(m.vertices.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(m.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const bool ascii = std::strcmp(format, "ascii") == 0, big = std::strcmp(format, "binary_big_endian") == 0;
  auto put_e = [&](auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    if (big)
      for (size_t i = 0; i < sizeof v / 2; ++i) std::swap(b[i], b[sizeof v - 1 - i]);
    s.append(b, sizeof v);
  };
  char line[128];
  for (const Vec3& v : m.vertices) {
    if (ascii) {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", v.x, v.y, v.z);
      s += line;
    } else {
      put_e(float(v.x)), put_e(float(v.y)), put_e(float(v.z));
    }
  }
  for (const auto& t : m.triangles) {
    if (ascii) {
      std::snprintf(line, sizeof line, "3 %u %u %u\n", t[0], t[1], t[2]);
      s += line;
    } else {
      s += char(3);
      put_e(int32_t(t[0])), put_e(int32_t(t[1])), put_e(int32_t(t[2]));
    }
  }
  return s;
}

std::string ascii_stl_of(const TriangleMesh& m) {
  std::string s = "solid corpus\n";
  char line[160];
  for (const auto& t : m.triangles) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (uint32_t v : t) {
      std::snprintf(line, sizeof line, "      vertex %.9g %.9g %.9g\n", m.vertices[v].x, m.vertices[v].y,
                    m.vertices[v].z);
      s += line;
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid corpus\n";
}

std::string off_of(const TriangleMesh& m) {
  std::string s =
      "OFF\n" + std::to_string(m.vertices.size()) + " " + std::to_string(m.triangles.size()) + " 0\n";
  char line[128];
  for (const Vec3& v : m.vertices) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", v.x, v.y, v.z);
    s += line;
  }
  for (const auto& t : m.triangles) {
    std::snprintf(line, sizeof line, "3 %u %u %u\n", t[0], t[1], t[2]);
    s += line;
  }
  return s;
}

// One mesh as glTF JSON around a binary buffer (positions, then uint32 indices): the buffer in a GLB's BIN
// chunk, or the URI given.
std::string gltf_json(const TriangleMesh& m, const std::string& uri,
                      const std::string& nodes = R"([{"mesh":0}])", const std::string& scene = "[0]") {
  const size_t pos = 12 * m.vertices.size(), idx = 12 * m.triangles.size();
  std::string j =
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":)" + scene + R"(}],"nodes":)" + nodes;
  j += R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],"accessors":[)";
  j += R"({"bufferView":0,"componentType":5126,"count":)" + std::to_string(m.vertices.size()) +
       R"(,"type":"VEC3"},)";
  j += R"({"bufferView":1,"componentType":5125,"count":)" + std::to_string(3 * m.triangles.size()) +
       R"(,"type":"SCALAR"}],)";
  j += R"("bufferViews":[{"buffer":0,"byteLength":)" + std::to_string(pos) +
       R"(},{"buffer":0,"byteOffset":)" + std::to_string(pos) + R"(,"byteLength":)" + std::to_string(idx) +
       "}],";
  j += R"("buffers":[{"byteLength":)" + std::to_string(pos + idx) +
       (uri.empty() ? "" : R"(,"uri":")" + uri + "\"") + "}]}";
  return j;
}
std::string gltf_buffer(const TriangleMesh& m) {
  std::string b;
  for (const Vec3& v : m.vertices) put(b, float(v.x)), put(b, float(v.y)), put(b, float(v.z));
  for (const auto& t : m.triangles) put(b, t[0]), put(b, t[1]), put(b, t[2]);
  return b;
}
std::string glb_of(std::string json, std::string bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string s = "glTF";
  put(s, uint32_t(2));
  put(s, uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  put(s, uint32_t(json.size()));
  s += "JSON";
  s += json;
  put(s, uint32_t(bin.size()));
  s += std::string("BIN\0", 4);
  return s + bin;
}

// Every text mesh: values that are not finite, too large, or not numbers, in place of a coordinate.
const char* kBadNumbers[] = {"nan", "inf",   "-inf",  "1e38", "-3e12", "1e400",
                             "abc", "1.0.0", "0x1p3", "--1",  "1e"};

void mesh_mutations(Corpus& c, const std::string& stem, const std::string& ext, const std::string& bytes,
                    bool counted, const char* commands) {
  // Truncations: refused wherever the format can tell (counts, lengths, end markers); OBJ cannot. Nor can a
  // text format whose last number is cut short ("3 10 20 3001" cut to "3 10 20 30" is another valid face):
  // the last cut, inside the last line, may stay valid there.
  const bool text = ext == "obj" || ext == "off" || (ext == "ply" && bytes.find("format ascii") < 64);
  const size_t cuts[] = {1, 16, 83, bytes.size() / 3, bytes.size() / 2, bytes.size() - 3};
  for (size_t k = 0; k < std::size(cuts); ++k)
    if (cuts[k] < bytes.size())
      c.add(stem + "-cut" + std::to_string(k) + "." + ext, bytes.substr(0, cuts[k]),
            counted && !(text && k + 1 == std::size(cuts)) ? "reject" : "any", commands);
  c.add(stem + "-empty." + ext, "", "reject", commands);
  // Bit flips, anywhere: the file may stay valid.
  uint64_t seed = std::hash<std::string>()(stem + ext);
  for (int flips : {1, 4, 16, 64})
    for (int k = 0; k < 4; ++k)
      c.add(stem + "-flip" + std::to_string(flips) + "-" + std::to_string(k) + "." + ext,
            flip_bits(bytes, flips, seed + uint64_t(97 * flips + k)), "any", commands);
}

// Values in place of a text mesh's first vertex coordinate, the token at or after `at`.
void text_value_mutations(Corpus& c, const std::string& stem, const std::string& ext,
                          const std::string& bytes, size_t at) {
  if (at >= bytes.size()) return;
  while (at < bytes.size() && (bytes[at] == ' ' || bytes[at] == '\n' || bytes[at] == '\r')) ++at;
  size_t end = at;
  while (end < bytes.size() && bytes[end] != ' ' && bytes[end] != '\n') ++end;
  for (size_t k = 0; k < std::size(kBadNumbers); ++k) {
    std::string s = bytes;
    s.replace(at, end - at, kBadNumbers[k]);
    c.add(stem + "-value" + std::to_string(k) + "." + ext, s, "reject");
  }
}

void binary_stl(Corpus& c, const std::string& stem, const std::string& b) {
  const uint32_t n = get_at<uint32_t>(b, 80);
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1e38f,
                       -3e12f};
  for (size_t k = 0; k < std::size(bad); ++k) {
    std::string s = b;
    put_at(s, 84 + 50 * (n / 2) + 12 + 4 * k, bad[k]);  // a vertex coordinate of the middle triangle
    c.add(stem + "-value" + std::to_string(k) + ".stl", s, "reject");
  }
  for (uint32_t count : {n + 1, n - 1, n * 1000, 0xFFFFFFFFu}) {
    std::string s = b;
    put_at(s, 80, count);
    c.add(stem + "-count" + std::to_string(count) + ".stl", s, "reject");
  }
}

void ascii_stl(Corpus& c, const std::string& stem, const std::string& s) {
  text_value_mutations(c, stem, "stl", s, s.find("vertex") + 6);
  // A facet of 2 and of 4 vertices; a missing endloop; no endsolid.
  const size_t v = s.find("vertex"), v2 = s.find("vertex", v + 1), line_end = s.find('\n', v2);
  std::string two = s;
  two.erase(v2, line_end + 1 - v2);
  c.add(stem + "-facet2.stl", two, "reject");
  std::string four = s;
  four.insert(v2, s.substr(v2, line_end + 1 - v2));
  c.add(stem + "-facet4.stl", four, "reject");
  c.add(stem + "-noendloop.stl", replace_first(s, "endloop", "endlop"), "reject");
  c.add(stem + "-noendsolid.stl", replace_first(s, "endsolid", "end", s.size() - 40), "reject");
}

void off_mutations(Corpus& c, const std::string& stem, const std::string& s) {
  text_value_mutations(c, stem, "off", s, s.find('\n', s.find('\n') + 1) + 1);  // after the counts line
  // The counts line: multiplied, negative, huge; a face naming missing vertices or with a huge count.
  const size_t counts = s.find('\n') + 1, counts_end = s.find('\n', counts);
  unsigned long long nv = 0, nf = 0;
  std::sscanf(s.c_str() + counts, "%llu %llu", &nv, &nf);
  auto with_counts = [&](const std::string& line) {
    std::string t = s;
    t.replace(counts, counts_end - counts, line);
    return t;
  };
  c.add(stem + "-counts-more.off", with_counts(std::to_string(nv) + " " + std::to_string(nf + 1) + " 0"),
        "reject");
  c.add(stem + "-counts-fewer.off", with_counts(std::to_string(nv) + " " + std::to_string(nf - 1) + " 0"),
        "reject");
  c.add(stem + "-counts-huge.off", with_counts("4000000000 4000000000 0"), "reject");
  c.add(stem + "-counts-negative.off", with_counts("-5 " + std::to_string(nf) + " 0"), "reject");
  const size_t last_face = s.rfind("\n3 ", s.size() - 2) + 1;
  for (const char* face :
       {"3 0 1 99999999", "3 0 1 -1", "3 0 1 2147483648", "2000000000 0 1 2", "-3 0 1 2", "2 0 1", "3 0 1"}) {
    std::string t = s;
    t.replace(last_face, s.find('\n', last_face) - last_face, face);
    c.add(stem + "-face" + std::to_string(std::hash<std::string>()(face) % 100000) + ".off", t, "reject");
  }
}

void ply_mutations(Corpus& c, const std::string& stem, const std::string& s) {
  const size_t vertex = s.find("element vertex ") + 15, vend = s.find('\n', vertex);
  const size_t face = s.find("element face ") + 13, fend = s.find('\n', face);
  const long long nv = std::atoll(s.c_str() + vertex), nf = std::atoll(s.c_str() + face);
  auto with = [&](size_t at, size_t end, const std::string& v) {
    std::string t = s;
    t.replace(at, end - at, v);
    return t;
  };
  c.add(stem + "-vcount-more.ply", with(vertex, vend, std::to_string(nv + 1)), "reject");
  c.add(stem + "-vcount-huge.ply", with(vertex, vend, "4000000000"), "reject");
  c.add(stem + "-vcount-negative.ply", with(vertex, vend, "-1"), "reject");
  c.add(stem + "-fcount-more.ply", with(face, fend, std::to_string(nf + 1)), "reject");
  c.add(stem + "-fcount-fewer.ply", with(face, fend, std::to_string(nf - 1)), "reject");
  c.add(stem + "-noend.ply", replace_first(s, "end_header", "end_head"), "reject");
  c.add(stem + "-type.ply", replace_first(s, "property float x", "property flot x"), "reject");
  c.add(stem + "-format.ply", replace_first(s, "format ", "format x"), "reject");
  const size_t data = s.find("end_header\n") + 11;
  if (s.find("format ascii") != std::string::npos) {
    text_value_mutations(c, stem, "ply", s, data);
    const size_t last_face = s.rfind("\n3 ", s.size() - 2) + 1;
    for (const char* f : {"3 0 1 99999999", "3 0 1 -1", "255 0 1 2", "2 0 1", "3 0 1 2.5"}) {
      std::string t = s;
      t.replace(last_face, s.find('\n', last_face) - last_face, f);
      c.add(stem + "-face" + std::to_string(std::hash<std::string>()(f) % 100000) + ".ply", t, "reject");
    }
  } else {
    const bool big = s.find("binary_big_endian") != std::string::npos;
    auto be = [big](float v) {
      if (big) {
        uint32_t u;
        std::memcpy(&u, &v, 4);
        u = __builtin_bswap32(u);
        std::memcpy(&v, &u, 4);
      }
      return v;
    };
    for (float v : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 1e38f}) {
      std::string t = s;
      put_at(t, data + 4, be(v));
      c.add(stem + "-value" + std::to_string(int(std::fpclassify(v))) + ".ply", t, "reject");
    }
    // The last face's corner count (the uchar 13 bytes from the end) and its last index.
    std::string t = s;
    t[s.size() - 13] = char(200);
    c.add(stem + "-listcount.ply", t, "reject");
    t = s;
    put_at(t, s.size() - 4, big ? __builtin_bswap32(uint32_t(nv + 5)) : uint32_t(nv + 5));
    c.add(stem + "-index.ply", t, "reject");
  }
}

void obj_mutations(Corpus& c, const std::string& stem, const std::string& s) {
  text_value_mutations(c, stem, "obj", s, s.find("\nv ") + 3);
  const size_t f = s.rfind("\nf ") + 1, fend = s.find('\n', f);
  for (const char* face : {"f 1 2 2147483648", "f 1 2 4294967297", "f 0 1 2", "f -1 -2 -999999999", "f 1 2",
                           "f 1 2 3x", "f 1 2 99999999999999999999"}) {
    std::string t = s;
    t.replace(f, fend - f, face);
    c.add(stem + "-face" + std::to_string(std::hash<std::string>()(face) % 100000) + ".obj", t, "reject");
  }
}

void gltf_cases(Corpus& c, const TriangleMesh& m) {
  const std::string bin = gltf_buffer(m);
  c.add("tri.bin", bin, "accept", "none");
  c.add("gltf-ok.gltf", gltf_json(m, "tri.bin"), "accept");
  c.add("gltf-ok.glb", glb_of(gltf_json(m, ""), bin), "accept");
  mesh_mutations(c, "gltf", "glb", glb_of(gltf_json(m, ""), bin), true, "all");
  auto json_case = [&](const std::string& name, const std::string& json) {
    c.add(name + ".gltf", json, "reject");
  };
  std::string deep = gltf_json(m, "tri.bin");
  deep.insert(1, R"("extras":)" + std::string(20000, '[') + std::string(20000, ']') + ",");
  json_case("gltf-deep", deep);
  std::string dag = "[";
  for (int i = 0; i < 40; ++i)
    dag += R"({"children":[)" + std::to_string(i + 1) + "," + std::to_string(i + 1) + "]},";
  json_case("gltf-dag", gltf_json(m, "tri.bin", dag + R"({"mesh":0}])"));
  json_case("gltf-cycle", gltf_json(m, "tri.bin", R"([{"mesh":0,"children":[1]},{"children":[0]}])"));
  json_case("gltf-scene-twice", gltf_json(m, "tri.bin", R"([{"mesh":0}])", "[0,0]"));
  json_case("gltf-node-missing", gltf_json(m, "tri.bin", R"([{"mesh":0}])", "[5]"));
  json_case("gltf-mesh-missing", gltf_json(m, "tri.bin", R"([{"mesh":3}])"));
  json_case("gltf-uri-up", gltf_json(m, "../tri.bin"));
  json_case("gltf-uri-abs", gltf_json(m, "/etc/passwd"));
  json_case("gltf-uri-missing", gltf_json(m, "nothere.bin"));
  json_case("gltf-uri-dev", gltf_json(m, "/dev/zero"));
  const std::string ok = gltf_json(m, "tri.bin");
  json_case("gltf-view-missing", replace_first(ok, R"("bufferView":1)", R"("bufferView":9)"));
  json_case("gltf-count-huge",
            replace_first(ok, R"("count":)" + std::to_string(m.vertices.size()), R"("count":4000000000)"));
  json_case("gltf-offset-huge", replace_first(ok, R"("byteOffset":)", R"("byteOffset":999999999)"));
  json_case("gltf-length-short",
            replace_first(ok, R"("byteLength":)" + std::to_string(bin.size()), R"("byteLength":7)"));
  json_case("gltf-indices-missing", replace_first(ok, R"("indices":1)", R"("indices":7)"));
  json_case("gltf-not-json", ok.substr(0, ok.size() / 2) + "}}}]]");
  json_case("gltf-data-uri-bad", gltf_json(m, "data:application/octet-stream;base64,@@@@"));
  // Draco references: an attribute id, a bufferView and an indices accessor that do not exist.
  std::string draco = replace_first(
      ok, R"("indices":1})",
      R"("indices":1,"extensions":{"KHR_draco_mesh_compression":{"bufferView":0,"attributes":{"POSITION":77}}}})");
  draco = replace_first(draco, R"("asset":)", R"("extensionsUsed":["KHR_draco_mesh_compression"],"asset":)");
  json_case("gltf-draco-data", draco);  // the buffer is not Draco data
  json_case("gltf-draco-view",
            replace_first(draco, R"("bufferView":0,"attributes")", R"("bufferView":9,"attributes")"));
  json_case("gltf-draco-indices", replace_first(draco, R"("indices":1,)", R"("indices":9,)"));
  // GLB containers: magic, version, lengths.
  const std::string glb = glb_of(gltf_json(m, ""), bin);
  std::string t = glb;
  t[0] = 'x';
  c.add("glb-magic.glb", t, "reject");
  t = glb;
  put_at(t, 4, uint32_t(1));
  c.add("glb-version.glb", t, "reject");
  t = glb;
  put_at(t, 8, uint32_t(0xFFFFFFF0u));
  c.add("glb-length.glb", t, "reject");
  t = glb;
  put_at(t, 12, uint32_t(0xFFFFFFF0u));
  c.add("glb-chunk.glb", t, "reject");
}

// Rewrites the header hash after a header field was changed: only the range checks can refuse the file.
void rehash_vxm(std::string& s) {
  const uint32_t header_size = get_at<uint32_t>(s, VS_VXM_OFF_HEADER_SIZE);
  if (header_size > s.size()) return;
  put_at(s, VS_VXM_OFF_HEADER_HASH,
         vs_vxm_header_hash(reinterpret_cast<const unsigned char*>(s.data()), header_size));
}
void rehash_vps(std::string& s) {
  const uint32_t header_size = get_at<uint32_t>(s, VS_VPS_OFF_HEADER_SIZE);
  if (header_size > s.size()) return;
  put_at(s, VS_VPS_OFF_HEADER_HASH,
         vs_vps_header_hash(reinterpret_cast<const unsigned char*>(s.data()), header_size));
}

void voxmap_cases(Corpus& c, const VoxmapData& good) {
  for (vs_encoding enc : {VS_ENCODING_F32, VS_ENCODING_I16}) {
    const std::string tag = enc == VS_ENCODING_F32 ? "vxm" : "vxm16";
    const std::string b = encode_voxmap(good, enc);
    c.add(tag + "-ok.vxm", b, "accept");
    const uint32_t header_size = get_at<uint32_t>(b, VS_VXM_OFF_HEADER_SIZE);
    for (size_t cut : {size_t(0), size_t(8), size_t(200), size_t(header_size), b.size() / 2, b.size() - 1})
      c.add(tag + "-cut" + std::to_string(cut) + ".vxm", b.substr(0, cut), "reject");
    uint64_t seed = 7;
    for (int k = 0; k < 8; ++k) {
      c.add(tag + "-hflip" + std::to_string(k) + ".vxm",
            flip_bits(b.substr(0, header_size), 1 + k, seed + k) + b.substr(header_size), "reject");
      c.add(tag + "-pflip" + std::to_string(k) + ".vxm", flip_bits(b, 1 + k, seed + 100 + k, header_size),
            "reject");
    }
    // Header fields out of range, checksums recomputed.
    struct Field {
      const char* name;
      size_t at;
      double value;
    } doubles[] = {{"voxel-nan", VS_VXM_OFF_VOXEL_SIZE, NAN},
                   {"voxel-zero", VS_VXM_OFF_VOXEL_SIZE, 0},
                   {"voxel-tiny", VS_VXM_OFF_VOXEL_SIZE, 1e-300},
                   {"voxel-huge", VS_VXM_OFF_VOXEL_SIZE, 1e300},
                   {"voxel-neg", VS_VXM_OFF_VOXEL_SIZE, -0.1},
                   {"origin-nan", VS_VXM_OFF_ORIGIN, NAN},
                   {"origin-huge", VS_VXM_OFF_ORIGIN + 8, 1e300},
                   {"bandin-nan", VS_VXM_OFF_BAND_IN, NAN},
                   {"bandin-huge", VS_VXM_OFF_BAND_IN, 1e12},
                   {"bandout-neg", VS_VXM_OFF_BAND_OUT, -5},
                   {"bandout-huge", VS_VXM_OFF_BAND_OUT, 2147483647.0},
                   {"min-nan", VS_VXM_OFF_VALUE_MIN, NAN},
                   {"max-inf", VS_VXM_OFF_VALUE_MAX, INFINITY},
                   {"max-neg", VS_VXM_OFF_VALUE_MAX, -1},
                   {"max-huge", VS_VXM_OFF_VALUE_MAX, 3e38},
                   {"scale-nan", VS_VXM_OFF_VALUE_SCALE, NAN}};
    for (const Field& f : doubles) {
      if (enc == VS_ENCODING_F32 && f.at == VS_VXM_OFF_VALUE_SCALE) continue;
      std::string t = b;
      put_at(t, f.at, f.value);
      rehash_vxm(t);
      c.add(tag + "-h-" + f.name + ".vxm", t, "reject");
    }
    struct UField {
      const char* name;
      size_t at;
      uint64_t value;
      int bytes;
    } ints[] = {{"dims0", VS_VXM_OFF_DIMS, 0, 4},
                {"dims-huge", VS_VXM_OFF_DIMS + 4, 1u << 21, 4},
                {"dims-more", VS_VXM_OFF_DIMS, good.dims[0] + 1, 4},
                {"encoding", VS_VXM_OFF_ENCODING, 7, 4},
                {"method", VS_VXM_OFF_METHOD, 99, 4},
                {"sign", VS_VXM_OFF_SIGN_MODE, 9, 4},
                {"values-off", VS_VXM_OFF_VALUES_OFFSET, 1ull << 40, 8},
                {"values-size", VS_VXM_OFF_VALUES_SIZE, 8, 8},
                {"classes-off", VS_VXM_OFF_CLASSES_OFFSET, 64, 8},
                {"params-huge", VS_VXM_OFF_PARAMS_SIZE, 0xFFFFFFF0u, 4},
                {"header-odd", VS_VXM_OFF_HEADER_SIZE, header_size + 1, 4},
                {"version", VS_VXM_OFF_VERSION, 2, 4}};
    for (const UField& f : ints) {
      std::string t = b;
      if (f.bytes == 4)
        put_at(t, f.at, uint32_t(f.value));
      else
        put_at(t, f.at, f.value);
      rehash_vxm(t);
      c.add(tag + "-h-" + f.name + ".vxm", t, "reject");
    }
    // Payloads out of range, encoded (so both checksums are right).
    const size_t mid = good.count() / 2;
    // (int16 codes are finite whatever the writer was given: only the f32 file can hold NaN or infinity.)
    for (float v : {NAN, INFINITY, -INFINITY, 3e38f}) {
      if (enc == VS_ENCODING_I16 && !std::isfinite(v)) continue;
      VoxmapData m = good;
      m.values[mid] = v;
      c.add(tag + "-p-value" + std::to_string(int(std::fpclassify(v))) + (v < 0 ? "n" : "") + ".vxm",
            encode_voxmap(m, enc), "reject");
    }
    VoxmapData m = good;
    m.classes[mid] = 3;
    c.add(tag + "-p-class.vxm", encode_voxmap(m, enc), "reject");
  }
}

void pointshell_cases(Corpus& c, const PointShellData& good) {
  const std::string b = encode_pointshell(good);
  c.add("vps-ok.vps", b, "accept");
  const uint32_t header_size = get_at<uint32_t>(b, VS_VPS_OFF_HEADER_SIZE);
  for (size_t cut : {size_t(0), size_t(8), size_t(300), size_t(header_size), b.size() / 2, b.size() - 1})
    c.add("vps-cut" + std::to_string(cut) + ".vps", b.substr(0, cut), "reject");
  for (int k = 0; k < 8; ++k) {
    c.add("vps-hflip" + std::to_string(k) + ".vps",
          flip_bits(b.substr(0, header_size), 1 + k, 11 + uint64_t(k)) + b.substr(header_size), "reject");
    c.add("vps-pflip" + std::to_string(k) + ".vps", flip_bits(b, 1 + k, 211 + uint64_t(k), header_size),
          "reject");
  }
  struct Field {
    const char* name;
    size_t at;
    double value;
  } doubles[] = {{"mass-nan", VS_VPS_OFF_MASS, NAN},
                 {"mass-neg", VS_VPS_OFF_MASS, -1},
                 {"mass-zero", VS_VPS_OFF_MASS, 0},
                 {"spacing-nan", VS_VPS_OFF_SPACING, NAN},
                 {"bbox-nan", VS_VPS_OFF_BBOX_MIN, NAN},
                 {"bbox-inverted", VS_VPS_OFF_BBOX_MAX, -1e6},
                 {"com-far", VS_VPS_OFF_CENTER_OF_MASS, 1e6},
                 {"inertia-nan", VS_VPS_OFF_INERTIA, NAN},
                 {"moment-neg", VS_VPS_OFF_PRINCIPAL_MOMENTS, -1},
                 {"moment-triangle", VS_VPS_OFF_PRINCIPAL_MOMENTS + 16, 1e6},
                 {"axes-nan", VS_VPS_OFF_PRINCIPAL_AXES, NAN}};
  for (const Field& f : doubles) {
    std::string t = b;
    put_at(t, f.at, f.value);
    rehash_vps(t);
    c.add("vps-h-" + std::string(f.name) + ".vps", t, "reject");
  }
  struct UField {
    const char* name;
    size_t at;
    uint32_t value;
  } ints[] = {{"points0", VS_VPS_OFF_POINT_COUNT, 0},
              {"points-huge", VS_VPS_OFF_POINT_COUNT, 0x3FFFFFFF},
              {"nodes0", VS_VPS_OFF_NODE_COUNT, 0},
              {"nodes-more", VS_VPS_OFF_NODE_COUNT, 0xFFFFFF},
              {"method", VS_VPS_OFF_METHOD, 9},
              {"params-huge", VS_VPS_OFF_PARAMS_SIZE, 0xFFFFFFF0u},
              {"header-odd", VS_VPS_OFF_HEADER_SIZE, header_size + 1}};
  for (const UField& f : ints) {
    std::string t = b;
    put_at(t, f.at, f.value);
    rehash_vps(t);
    c.add("vps-h-" + std::string(f.name) + ".vps", t, "reject");
  }
  // Payloads: what the checksums cannot see (a long or zero normal, a NaN or far point, spheres that do not
  // bound their points, hierarchy ranges out of bounds).
  const size_t mid = good.points.size() / 2;
  auto payload = [&](const std::string& name, auto change) {
    PointShellData s = good;
    change(s);
    c.add("vps-p-" + name + ".vps", encode_pointshell(s), "reject");
  };
  payload("normal-long", [&](PointShellData& s) { s.normals[mid] = {1700, 0, 0}; });
  payload("normal-zero", [&](PointShellData& s) { s.normals[mid] = {0, 0, 0}; });
  payload("normal-nan", [&](PointShellData& s) { s.normals[mid][1] = NAN; });
  payload("point-nan", [&](PointShellData& s) { s.points[mid][0] = NAN; });
  payload("point-far", [&](PointShellData& s) { s.points[mid][2] = 1e6f; });
  payload("radius-zero", [&](PointShellData& s) {
    for (auto& n : s.nodes)
      if (n.child_count == 0) n.radius = 0;
  });
  payload("radius-nan", [&](PointShellData& s) { s.nodes[0].radius = NAN; });
  payload("node-range", [&](PointShellData& s) { s.nodes.back().count = 1u << 30; });
  payload("node-child", [&](PointShellData& s) { s.nodes[0].first_child = 0xFFFFFF; });
  payload("node-rep", [&](PointShellData& s) { s.nodes[0].representative = 0xFFFFFFF; });
}

int run(const std::string& mesh_dir, const std::string& out) {
  Corpus c{out, std::ofstream(out + "/MANIFEST.tsv"), 0};
  if (!c.manifest) {
    std::fprintf(stderr, "voxshell_hostile_corpus: cannot write %s/MANIFEST.tsv\n", out.c_str());
    return 1;
  }
  c.manifest << "# file\texpect\tcommands (tests/hostile/make_corpus.cpp)\n";
  auto read = [&](const std::string& name) {
    auto b = read_file_bytes(mesh_dir + "/" + name);
    if (!b.ok()) {
      std::fprintf(stderr, "voxshell_hostile_corpus: %s\n", b.status().message().c_str());
      std::exit(1);
    }
    return b.value();
  };
  // Shared meshes in their own formats, and small ones written here in the formats they lack.
  const std::string lever = read("lever.stl"), hinge = read("hinge.stl"),
                    spot = read("spot_triangulated.obj"), elephant = read("elephant-with-holes.off"),
                    fandisk = read("fandisk.off");
  auto lever_mesh = load_mesh(mesh_dir + "/lever.stl");
  auto fandisk_mesh = load_mesh(mesh_dir + "/fandisk.off");
  if (!lever_mesh.ok() || !fandisk_mesh.ok()) return 1;
  const TriangleMesh& small = lever_mesh.value();
  const std::string ply_ascii = ply_of(small, "ascii"), ply_le = ply_of(small, "binary_little_endian"),
                    ply_be = ply_of(small, "binary_big_endian"), stl_ascii = ascii_stl_of(small),
                    off_small = off_of(small);
  for (const auto& [name, bytes] :
       std::vector<std::pair<std::string, std::string>>{{"lever.stl", lever},
                                                        {"hinge.stl", hinge},
                                                        {"spot.obj", spot},
                                                        {"elephant.off", elephant},
                                                        {"fandisk.off", fandisk},
                                                        {"lever-ascii.ply", ply_ascii},
                                                        {"lever-le.ply", ply_le},
                                                        {"lever-be.ply", ply_be},
                                                        {"lever-ascii.stl", stl_ascii},
                                                        {"lever.off", off_small}})
    c.add("ok-" + name, bytes, "accept");
  mesh_mutations(c, "lever", "stl", lever, true, "all");
  binary_stl(c, "lever", lever);
  mesh_mutations(c, "hinge", "stl", hinge, true, "all");
  ascii_stl(c, "hinge", hinge);
  ascii_stl(c, "leverascii", stl_ascii);
  mesh_mutations(c, "spot", "obj", spot, false, "all");
  obj_mutations(c, "spot", spot);
  mesh_mutations(c, "elephant", "off", elephant, true, "all");
  off_mutations(c, "elephant", elephant);
  off_mutations(c, "lever", off_small);
  mesh_mutations(c, "fandisk", "off", fandisk, true, "cheap");
  for (const auto& [stem, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"plyascii", ply_ascii}, {"plyle", ply_le}, {"plybe", ply_be}}) {
    mesh_mutations(c, stem, "ply", bytes, true, "all");
    ply_mutations(c, stem, bytes);
  }
  // The large shared glTF, GLB and binary PLY: truncations only, with the cheap commands.
  const std::string glb = read("2CylinderEngine.glb"), cyc = read("cycloidal.ply"),
                    gltf = read("2CylinderEngine.gltf");
  for (size_t cut : {size_t(20), glb.size() / 2, glb.size() - 5})
    c.add("engine-cut" + std::to_string(cut) + ".glb", glb.substr(0, cut), "reject", "cheap");
  for (size_t cut : {size_t(300), cyc.size() / 2, cyc.size() - 5})
    c.add("cycloidal-cut" + std::to_string(cut) + ".ply", cyc.substr(0, cut), "reject", "cheap");
  for (size_t cut : {size_t(100), gltf.size() / 2})
    c.add("engine-cut" + std::to_string(cut) + ".gltf", gltf.substr(0, cut), "reject", "cheap");
  gltf_cases(c, small);
  // voxshell's own files from analytic shapes: a sphere's voxmap and point shell.
  const TriangleMesh sphere = shapes::make_icosphere({0, 0, 0}, 0.5, 3);
  VoxelizeOptions vo;
  vo.resolution = 20;
  auto vm = voxelize(sphere, vo);
  PointShellOptions po;
  po.points = 400;
  po.mass = 1;
  auto ps = build_point_shell(shapes::make_icosphere({0, 0, 0}, 0.2, 3), po);
  if (!vm.ok() || !ps.ok()) return 1;
  voxmap_cases(c, vm.value());
  pointshell_cases(c, ps.value());
  std::printf("%d files in %s\n", c.files, out.c_str());
  return 0;
}

}  // namespace
}  // namespace voxshell

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: voxshell_hostile_corpus MESH_DIR OUT_DIR\n");
    return 2;
  }
  return voxshell::run(argv[1], argv[2]);
}
