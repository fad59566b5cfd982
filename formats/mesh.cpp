#include "formats/mesh.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <unordered_map>

#include "formats/atomic_file.h"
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

StatusOr<TriangleMesh> load_mesh(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return Status{Code::kNotFound, path + ": cannot open the mesh: " + std::strerror(errno)};
  if (S_ISDIR(st.st_mode)) return Status{Code::kInvalidInput, path + ": is a directory, not a mesh file"};
  if (st.st_size == 0) return Status{Code::kInvalidInput, path + ": the file is empty"};
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return Status{Code::kIoError, path + ": cannot read the file: " + std::strerror(errno)};
  }
  const std::string ext = lower_ext(path);
  StatusOr<TriangleMesh> r = Status{Code::kUnsupported, ""};
  if (ext == "obj" || ext == "stl" || ext == "ply" || ext == "off") {
    r = load_mesh_openmesh(path, ext);
  } else if (ext == "gltf" || ext == "glb") {
    r = load_mesh_gltf(path);
  } else {
    return Status{Code::kUnsupported,
                  path + ": unknown mesh format '." + ext + "'; supported: .obj .stl .ply .off .gltf .glb"};
  }
  if (!r.ok()) return r;
  TriangleMesh& mesh = r.value();
  for (const auto& v : mesh.vertices)
    if (!all_finite(v))
      return Status{Code::kInvalidInput,
                    path +
                        ": a vertex has a non-finite coordinate (NaN or infinity); the file "
                        "is corrupt"};
  weld_identical_vertices(mesh);
  if (mesh.triangles.empty())
    return Status{Code::kInvalidInput,
                  path + ": the file holds no triangles (a point cloud, or an empty mesh)"};
  mesh.source_hash = hash_file(path);
  return r;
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
