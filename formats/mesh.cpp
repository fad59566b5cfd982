#include "formats/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unordered_map>

#include "formats/atomic_file.h"
#include "formats/mesh_builder.h"
#include "voxshell/voxmap.h"

namespace voxshell {
namespace {
struct BitKey {
  uint64_t a, b, c;
  bool operator==(const BitKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct BitKeyHash {
  size_t operator()(const BitKey& k) const {
    uint64_t h = k.a * 0x9E3779B97F4A7C15ull ^ (k.b + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full ^ k.c;
    return size_t(h ^ (h >> 29));
  }
};
uint64_t bits(double d) {
  if (d == 0) d = 0;  // -0 and +0 are the same position
  uint64_t u;
  std::memcpy(&u, &d, 8);
  return u;
}
std::string lower_ext(const std::string& path) {
  auto dot = path.find_last_of('.');
  auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}
}  // namespace

void weld_identical_vertices(TriangleMesh& mesh) {
  std::unordered_map<BitKey, uint32_t, BitKeyHash> first;
  first.reserve(mesh.vertices.size());
  std::vector<uint32_t> remap(mesh.vertices.size());
  std::vector<Vec3> kept;
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t) used[v] = 1;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!used[i]) continue;
    const Vec3& p = mesh.vertices[i];
    auto [it, inserted] = first.emplace(BitKey{bits(p.x), bits(p.y), bits(p.z)}, uint32_t(kept.size()));
    if (inserted) kept.push_back(p);
    remap[i] = it->second;
  }
  for (auto& t : mesh.triangles)
    for (auto& v : t) v = remap[v];
  mesh.vertices = std::move(kept);
}

uint64_t hash_file(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes.ok()) return 0;
  return vs_xxh64(bytes->data(), bytes->size(), 0);
}

namespace {
bool known_format(const std::string& ext) {
  return ext == "obj" || ext == "stl" || ext == "ply" || ext == "off" || ext == "gltf" || ext == "glb";
}
Status unknown_format(const std::string& path, const std::string& ext) {
  return {Code::kUnsupported,
          path + ": unknown mesh format '." + ext + "'; supported: .obj .stl .ply .off .gltf .glb"};
}
}  // namespace

StatusOr<TriangleMesh> parse_mesh(std::string_view bytes, const std::string& path, const std::string& ext,
                                  const MeshReadOptions& options) {
  if (!known_format(ext)) return unknown_format(path, ext);
  if (bytes.empty()) return Status{Code::kInvalidInput, path + ": the file is empty"};
  StatusOr<TriangleMesh> r = ext == "obj"   ? parse_obj(bytes, path)
                             : ext == "stl" ? parse_stl(bytes, path)
                             : ext == "ply" ? parse_ply(bytes, path)
                             : ext == "off" ? parse_off(bytes, path)
                                            : parse_gltf(bytes, path, ext == "glb", options);
  if (!r.ok()) return r;
  TriangleMesh& mesh = r.value();
  if (mesh.triangles.size() > options.max_triangles)
    return Status{Code::kInvalidInput, path + ": " + std::to_string(mesh.triangles.size()) +
                                           " triangles, more than the " +
                                           std::to_string(options.max_triangles) + " one mesh may have"};
  weld_identical_vertices(mesh);
  if (mesh.triangles.empty())
    return Status{Code::kInvalidInput,
                  path + ": the file holds no triangles (a point cloud, or an empty mesh)"};
  return r;
}

StatusOr<TriangleMesh> load_mesh(const std::string& path, const MeshReadOptions& options) {
  const std::string ext = lower_ext(path);
  if (!known_format(ext)) return unknown_format(path, ext);
  ASSIGN_OR_RETURN(const std::string bytes, read_file_bytes(path));
  ASSIGN_OR_RETURN(TriangleMesh mesh, parse_mesh(bytes, path, ext, options));
  mesh.source_hash = vs_xxh64(bytes.data(), bytes.size(), 0);
  return mesh;
}

namespace {
Status write_text_atomic(const std::string& path, const std::string& text) {
  return write_file_atomic(path, text.data(), text.size());
}
void append_vertex(std::string& out, const char* prefix, const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s%.17g %.17g %.17g\n", prefix, v.x, v.y, v.z);
  out += buf;
}
}  // namespace

Status write_mesh_obj(const TriangleMesh& mesh, const std::string& path) {
  std::string out;
  for (const auto& v : mesh.vertices) append_vertex(out, "v ", v);
  char buf[64];
  for (const auto& t : mesh.triangles) {
    std::snprintf(buf, sizeof buf, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += buf;
  }
  return write_text_atomic(path, out);
}

}  // namespace voxshell
